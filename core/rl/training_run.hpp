#pragma once
// The train-and-evaluate loop, one schedule for every driver (`rotorlab train`, the
// browser's session and its worker, the session's native reference): train up to the
// next evaluation, every `interval` steps and at the end of training, stop there, and
// evaluate the policy under the run's evaluation setting. After an evaluation whose
// curve passes the flight screen (flight_check.hpp), the full flight check follows,
// until the run has flown once; a run trained "until it flies" ends there, and one that
// never flies keeps the best policy its curve saw. The driver decides how many steps a
// call may take (to stay responsive) and reports the results its own way.
#include <cstdint>
#include <memory>
#include <optional>

#include "core/rl/evaluation.hpp"
#include "core/rl/flight_check.hpp"
#include "core/rl/trainer.hpp"
#include "core/rl/training_config.hpp"

namespace rotorlab {

constexpr int64_t kDefaultEvaluationInterval = 10000;

// When the run first flew: the step, the driver's clock then (seconds, every evaluation
// and check included), and the check's numbers.
struct FlightRecord {
  int64_t step = 0;
  double seconds = 0;
  FlightCheckResult check;
};

// Its JSON (run.json's "flew"): step, seconds, check (flight_check_to_json). from_json
// throws nlohmann's exception naming what is missing.
nlohmann::json flight_record_to_json(const FlightRecord& r);
FlightRecord flight_record_from_json(const nlohmann::json& j);

class TrainingRun {
 public:
  // Evaluates in `setting` (evaluation_setting: the training configuration with overrides).
  TrainingRun(Trainer& trainer, int64_t evaluation_interval, EvaluationSetting setting, bool until_flying = false);
  // Evaluates in the training model and MDP.
  TrainingRun(Trainer& trainer, int64_t evaluation_interval, bool until_flying = false);

  // The step of the next evaluation: the next multiple of the interval, or the last step.
  int64_t next_evaluation() const;
  // Trains up to `steps` (at least 1) more steps, never past next_evaluation(); true when
  // training stopped there, i.e. an evaluation is due now.
  bool train(int64_t steps);
  // The budget is spent, or the run trains until it flies and it has flown.
  bool finished() const;
  bool until_flying() const { return until_flying_; }

  // The current policy's evaluation, whole or in pieces (PolicyEvaluation).
  EvaluationResult evaluate(int episodes, uint64_t seed) const;
  std::unique_ptr<PolicyEvaluation> start_evaluation(int episodes, uint64_t seed) const;

  // Called with each learning-curve evaluation of the current policy: keeps it as the
  // best so far if its curve is, and says whether the full flight check is due (the
  // screen passes and the run has not flown yet).
  bool evaluated(const EvaluationResult& curve);
  // The full check of the current policy under the paper's conditions (whatever the
  // curve's setting), whole or in pieces; record its result with checked().
  FlightCheckResult check_flight() const;
  std::unique_ptr<FlightCheck> start_flight_check() const;
  void checked(const FlightCheckResult& check, double seconds);

  const std::optional<FlightRecord>& flight() const { return flight_; }
  // A resumed run's earlier flight (run.json keeps it), so it is not checked again.
  void restore_flight(const FlightRecord& record) { flight_ = record; }
  // The policy to keep: the current one, unless the run trains until it flies, has not
  // flown, and an earlier evaluation's curve was better (best_step() says which).
  const nn::Mlp<float>& kept_policy() const;
  int64_t kept_step() const;

 private:
  bool keeps_best() const { return until_flying_ && !flight_ && best_step_ >= 0; }
  Trainer* trainer_;
  int64_t interval_;
  EvaluationSetting setting_, paper_setting_;
  bool until_flying_;
  std::optional<FlightRecord> flight_;
  nn::Mlp<float> best_policy_;
  EvaluationResult best_curve_;
  int64_t best_step_ = -1;
};

}  // namespace rotorlab
