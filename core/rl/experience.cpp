#include "core/rl/experience.hpp"

#include <cstdio>

namespace rotorlab {

Experience::Experience(const TrainingConfig& config)
    : config_(config),
      env_(config.model, config.mdp),
      curriculum_(config.mdp),
      // Room for every transition plus one final state per episode (episodes of at least
      // four steps on average); beyond that the ring overwrites the oldest records.
      buffer_(env_.config(), config.total_steps + config.total_steps / 4 + 2),
      env_rng_(config.seed, 0),
      observation_(static_cast<size_t>(config.mdp.actor_observation_dim())),
      privileged_(static_cast<size_t>(config.mdp.privileged_observation_dim())) {}

void Experience::observe() {
  // The actor's noisy observation, and the privileged values of the same instant.
  env_.observe(observation_.data(), nullptr, env_rng_);
  env_.write_privileged(privileged_.data());
}

const std::vector<float>& Experience::observation_to_act_on() {
  if (episode_over_) {
    env_.reset(env_rng_);
    observe();
    episode_over_ = false;
  }
  return observation_;
}

void Experience::take(const float action[4], TrainingTiming& timing) {
  const auto t = TimingClock::now();
  const int episode_step = env_.steps();
  const StepResult r = env_.step(action, curriculum_.weights());
  buffer_.add_transition(observation_.data(), privileged_.data(), action, r.reward, episode_step);
  observe();
  if (r.terminated || r.truncated) {
    buffer_.add_final(observation_.data(), privileged_.data(), r.terminated ? RecordKind::terminated : RecordKind::truncated,
                      env_.steps());
    episode_over_ = true;
  }
  ++step_;
  timing.simulation += seconds_since(t);
  // Curriculum at 100k, 200k, ...: harsher weights, and the stored rewards follow.
  if (curriculum_.due(step_)) {
    const auto c = TimingClock::now();
    curriculum_.advance();
    if (config_.reward_recalculation) buffer_.recalculate_rewards(curriculum_.weights());
    timing.curriculum += seconds_since(c);
  }
}

void Experience::diverged(const std::string& what, const char* setting, double value) {
  char likely[160];
  std::snprintf(likely, sizeof likely, "; the likely cause is %s = %g being too high", setting, value);
  divergence_ = "training diverged at step " + std::to_string(step_) + ": " + what + likely;
  throw TrainingDiverged(divergence_);
}

void Experience::check() const {
  if (!divergence_.empty()) throw TrainingDiverged(divergence_);
}

void Experience::visit_random_stream(const Trainer::StateVisitor& visit) { visit("random_streams", &env_rng_, sizeof(Rng)); }

void Experience::visit_environment_and_acting(const Trainer::StateVisitor& visit) {
  env_.for_each_state([&visit](void* data, size_t bytes) { visit("environment", data, bytes); });
  visit("acting", observation_.data(), observation_.size() * sizeof(float));
  visit("acting", privileged_.data(), privileged_.size() * sizeof(float));
  visit("acting", &episode_over_, sizeof episode_over_);
  visit("acting", &step_, sizeof step_);
}

void Experience::visit_curriculum_and_buffer(const Trainer::StateVisitor& visit, ReplayBuffer::Layout layout) {
  RewardWeights weights = curriculum_.weights();
  visit("curriculum", &weights, sizeof weights);
  curriculum_.set_weights(weights);
  buffer_.for_each_array([&visit](void* data, size_t bytes) { visit("replay_buffer", data, bytes); }, layout);
}

}  // namespace rotorlab
