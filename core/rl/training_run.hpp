#pragma once
// The train-and-evaluate loop, one schedule for every driver (`rotorlab train`, the
// browser's session and its worker, the session's native reference): train up to the
// next evaluation, every `interval` steps and at the end of training, stop there, and
// evaluate the policy under the run's evaluation setting. The driver decides how many
// steps a call may take (to stay responsive) and reports the results its own way.
#include <cstdint>
#include <memory>

#include "core/rl/evaluation.hpp"
#include "core/rl/td3.hpp"
#include "core/rl/training_config.hpp"

namespace rotorlab {

constexpr int64_t kDefaultEvaluationInterval = 10000;

class TrainingRun {
 public:
  // Evaluates in `setting` (evaluation_setting: the training configuration with overrides).
  TrainingRun(Td3& td3, int64_t evaluation_interval, EvaluationSetting setting);
  // Evaluates in the training model and MDP.
  TrainingRun(Td3& td3, int64_t evaluation_interval);

  // The step of the next evaluation: the next multiple of the interval, or the last step.
  int64_t next_evaluation() const;
  // Trains up to `steps` (at least 1) more steps, never past next_evaluation(); true when
  // training stopped there, i.e. an evaluation is due now.
  bool train(int64_t steps);

  // The current policy's evaluation, whole or in pieces (PolicyEvaluation).
  EvaluationResult evaluate(int episodes, uint64_t seed) const;
  std::unique_ptr<PolicyEvaluation> start_evaluation(int episodes, uint64_t seed) const;

 private:
  Td3* td3_;
  int64_t interval_;
  EvaluationSetting setting_;
};

}  // namespace rotorlab
