#include "core/rl/training_run.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace rotorlab {

TrainingRun::TrainingRun(Td3& td3, int64_t evaluation_interval, EvaluationSetting setting, bool until_flying)
    : td3_(&td3),
      interval_(evaluation_interval),
      setting_(std::move(setting)),
      paper_setting_(evaluation_setting(td3.config(), nlohmann::json::object())),
      until_flying_(until_flying),
      best_policy_(td3.policy()) {
  if (evaluation_interval < 1)
    throw std::invalid_argument("the evaluation interval must be at least 1 step, got " +
                                std::to_string(evaluation_interval));
}

TrainingRun::TrainingRun(Td3& td3, int64_t evaluation_interval, bool until_flying)
    : TrainingRun(td3, evaluation_interval, EvaluationSetting{td3.model(), td3.mdp()}, until_flying) {}

int64_t TrainingRun::next_evaluation() const {
  return std::min((td3_->step() / interval_ + 1) * interval_, td3_->config().td3.total_steps);
}

bool TrainingRun::train(int64_t steps) {
  if (steps < 1) throw std::invalid_argument("train: at least 1 step, got " + std::to_string(steps));
  if (finished()) return false;
  td3_->run(std::min(steps, next_evaluation() - td3_->step()));
  return td3_->step() % interval_ == 0 || td3_->finished();
}

bool TrainingRun::finished() const { return td3_->finished() || (until_flying_ && flight_); }

EvaluationResult TrainingRun::evaluate(int episodes, uint64_t seed) const {
  return evaluate_policy(td3_->policy(), setting_.model, setting_.mdp, episodes, seed, &td3_->helper());
}

std::unique_ptr<PolicyEvaluation> TrainingRun::start_evaluation(int episodes, uint64_t seed) const {
  return std::make_unique<PolicyEvaluation>(td3_->policy(), setting_.model, setting_.mdp, episodes, seed,
                                            &td3_->helper());
}

bool TrainingRun::evaluated(const EvaluationResult& curve) {
  const bool better = best_step_ < 0 || curve.length_mean > best_curve_.length_mean ||
                      (curve.length_mean == best_curve_.length_mean && curve.return_mean >= best_curve_.return_mean);
  if (until_flying_ && better) {
    best_policy_ = td3_->policy();  // same shapes: no allocation
    best_curve_ = curve;
    best_step_ = td3_->step();
  }
  return !flight_ && passes_flight_screen(curve);
}

FlightCheckResult TrainingRun::check_flight() const {
  return rotorlab::check_flight(td3_->policy(), paper_setting_.model, paper_setting_.mdp, kFlightCheckEpisodes,
                                kFlightCheckSeed, {}, &td3_->helper());
}

std::unique_ptr<FlightCheck> TrainingRun::start_flight_check() const {
  return std::make_unique<FlightCheck>(td3_->policy(), paper_setting_.model, paper_setting_.mdp, kFlightCheckEpisodes,
                                       kFlightCheckSeed, FlightBar{}, &td3_->helper());
}

void TrainingRun::checked(const FlightCheckResult& check, double seconds) {
  if (check.flies && !flight_) flight_ = FlightRecord{td3_->step(), seconds, check};
}

nlohmann::json flight_record_to_json(const FlightRecord& r) {
  return {{"step", r.step}, {"seconds", r.seconds}, {"check", flight_check_to_json(r.check)}};
}

FlightRecord flight_record_from_json(const nlohmann::json& j) {
  FlightRecord r{j.at("step").get<int64_t>(), j.at("seconds").get<double>(), {}};
  const nlohmann::json& c = j.at("check");
  r.check.flies = c.at("flies").get<bool>();
  r.check.episodes.length_mean = c.at("episode_length_mean").get<double>();
  if (c.contains("hover_survival")) {  // a check whose episodes missed the bar flew no hover test
    r.check.hover.survival = c.at("hover_survival").get<double>();
    r.check.hover.position_error_xy_m = c.at("hover_position_error_xy_m").get<double>();
  }
  return r;
}

const nn::Mlp<float>& TrainingRun::kept_policy() const { return keeps_best() ? best_policy_ : td3_->policy(); }

int64_t TrainingRun::kept_step() const { return keeps_best() ? best_step_ : td3_->step(); }

}  // namespace rotorlab
