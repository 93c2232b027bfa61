#include "core/rl/training_run.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace rotorlab {

TrainingRun::TrainingRun(Trainer& trainer, int64_t evaluation_interval, EvaluationSetting setting, bool until_flying)
    : trainer_(&trainer),
      interval_(evaluation_interval),
      setting_(std::move(setting)),
      paper_setting_(evaluation_setting(trainer.config(), nlohmann::json::object())),
      until_flying_(until_flying),
      best_policy_(trainer.policy()) {
  if (evaluation_interval < 1)
    throw std::invalid_argument("the evaluation interval must be at least 1 step, got " +
                                std::to_string(evaluation_interval));
}

TrainingRun::TrainingRun(Trainer& trainer, int64_t evaluation_interval, bool until_flying)
    : TrainingRun(trainer, evaluation_interval, EvaluationSetting{trainer.model(), trainer.mdp()}, until_flying) {}

int64_t TrainingRun::next_evaluation() const {
  return std::min((trainer_->step() / interval_ + 1) * interval_, trainer_->config().total_steps);
}

bool TrainingRun::train(int64_t steps) {
  if (steps < 1) throw std::invalid_argument("train: at least 1 step, got " + std::to_string(steps));
  if (finished()) return false;
  trainer_->run(std::min(steps, next_evaluation() - trainer_->step()));
  return trainer_->step() % interval_ == 0 || trainer_->finished();
}

bool TrainingRun::finished() const { return trainer_->finished() || (until_flying_ && flight_); }

EvaluationResult TrainingRun::evaluate(int episodes, uint64_t seed) const {
  return evaluate_policy(trainer_->policy(), setting_.model, setting_.mdp, episodes, seed, &trainer_->helper());
}

std::unique_ptr<PolicyEvaluation> TrainingRun::start_evaluation(int episodes, uint64_t seed) const {
  return std::make_unique<PolicyEvaluation>(trainer_->policy(), setting_.model, setting_.mdp, episodes, seed,
                                            &trainer_->helper());
}

bool TrainingRun::evaluated(const EvaluationResult& curve) {
  const bool better = best_step_ < 0 || curve.length_mean > best_curve_.length_mean ||
                      (curve.length_mean == best_curve_.length_mean && curve.return_mean >= best_curve_.return_mean);
  if (until_flying_ && better) {
    best_policy_ = trainer_->policy();  // same shapes: no allocation
    best_curve_ = curve;
    best_step_ = trainer_->step();
  }
  return !flight_ && passes_flight_screen(curve);
}

FlightCheckResult TrainingRun::check_flight() const {
  return rotorlab::check_flight(trainer_->policy(), paper_setting_.model, paper_setting_.mdp, kFlightCheckEpisodes,
                                kFlightCheckSeed, {}, &trainer_->helper());
}

std::unique_ptr<FlightCheck> TrainingRun::start_flight_check() const {
  return std::make_unique<FlightCheck>(trainer_->policy(), paper_setting_.model, paper_setting_.mdp, kFlightCheckEpisodes,
                                       kFlightCheckSeed, FlightBar{}, &trainer_->helper());
}

void TrainingRun::checked(const FlightCheckResult& check, double seconds) {
  if (check.flies && !flight_) flight_ = FlightRecord{trainer_->step(), seconds, check};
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

const nn::Mlp<float>& TrainingRun::kept_policy() const { return keeps_best() ? best_policy_ : trainer_->policy(); }

int64_t TrainingRun::kept_step() const { return keeps_best() ? best_step_ : trainer_->step(); }

}  // namespace rotorlab
