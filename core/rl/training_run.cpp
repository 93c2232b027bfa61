#include "core/rl/training_run.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace rotorlab {

TrainingRun::TrainingRun(Td3& td3, int64_t evaluation_interval, EvaluationSetting setting)
    : td3_(&td3), interval_(evaluation_interval), setting_(std::move(setting)) {
  if (evaluation_interval < 1)
    throw std::invalid_argument("the evaluation interval must be at least 1 step, got " +
                                std::to_string(evaluation_interval));
}

TrainingRun::TrainingRun(Td3& td3, int64_t evaluation_interval)
    : TrainingRun(td3, evaluation_interval, EvaluationSetting{td3.model(), td3.mdp()}) {}

int64_t TrainingRun::next_evaluation() const {
  return std::min((td3_->step() / interval_ + 1) * interval_, td3_->config().td3.total_steps);
}

bool TrainingRun::train(int64_t steps) {
  if (steps < 1) throw std::invalid_argument("train: at least 1 step, got " + std::to_string(steps));
  td3_->run(std::min(steps, next_evaluation() - td3_->step()));
  return td3_->step() % interval_ == 0 || td3_->finished();
}

EvaluationResult TrainingRun::evaluate(int episodes, uint64_t seed) const {
  return evaluate_policy(td3_->policy(), setting_.model, setting_.mdp, episodes, seed);
}

std::unique_ptr<PolicyEvaluation> TrainingRun::start_evaluation(int episodes, uint64_t seed) const {
  return std::make_unique<PolicyEvaluation>(td3_->policy(), setting_.model, setting_.mdp, episodes, seed);
}

}  // namespace rotorlab
