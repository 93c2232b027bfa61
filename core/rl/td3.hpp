#pragma once
// TD3 for the paper's Crazyflie MDP (reference §3), readable top to bottom: networks,
// optimisers and the loop, on the experience every algorithm shares (environment, replay
// buffer, curriculum: experience.hpp); run(n) takes n environment steps, training as it goes. Built from a TrainingConfig (its hyperparameters:
// Td3Config, td3_config.hpp).
// Twin critics see the privileged observation (asymmetric actor-critic); they learn from
// one batch and one target (Td3Config::shared_critic_batch) or each from its own, as the
// paper's code does, and the two critic updates run on two threads. The actor is
// updated every second critic update (policy delay), targets by Polyak averaging.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/nn/adam.hpp"
#include "core/nn/mlp.hpp"
#include "core/rl/off_policy_trainer.hpp"
#include "core/rl/training_config.hpp"

namespace rotorlab {

class Td3 final : public OffPolicyTrainer {
 public:
  explicit Td3(const TrainingConfig& config);
  ~Td3() override;

  int64_t run(int64_t n) override;
  // The deployed policy: the actor's Polyak average, or the actor itself
  // (Td3Config::deploy_polyak_actor).
  const nn::Mlp<float>& policy() const override { return config_.td3.deploy_polyak_actor ? actor_target_ : actor_; }
  void act(const float* observations, int n, float* actions) const override;
  bool finite() const override;

  // TD3's own: the networks behind the policy, the exploration noise, the buffer.
  const nn::Mlp<float>& actor() const { return actor_; }
  const nn::Mlp<float>& actor_target() const { return actor_target_; }
  float exploration_noise() const { return exploration_sigma_; }
  const ReplayBuffer& replay_buffer() const { return experience_.buffer(); }

 protected:
  void visit_state(const StateVisitor& visit, ReplayBuffer::Layout layout) override;

 private:
  struct CriticBatch;
  struct CriticWorker;
  struct ActorHalf;
  void update_critics();
  void update_actor();
  // Td3Config::learning_rate_scale for this run: set on the optimisers before each update.
  double learning_rate_scale(int64_t step) const { return config_.td3.learning_rate_scale(step, config_.total_steps); }

  int critic_input_dim_;

  nn::Mlp<float> actor_, actor_target_;
  nn::Mlp<float> critics_[2], critic_targets_[2];
  nn::Adam<float> actor_optimizer_, critic_optimizers_[2];

  Rng exploration_rng_, actor_batch_rng_;
  std::unique_ptr<CriticWorker> critic_workers_[2];
  std::unique_ptr<CriticBatch> shared_batch_;  // the critics' batch when they share one

  mutable nn::MlpWorkspace<float> act_workspace_;
  // Actor update: the batch in two halves, one per thread, gradients summed.
  std::unique_ptr<ActorHalf> actor_halves_[2];
  std::vector<int64_t> actor_indices_;

  float exploration_sigma_;
};

}  // namespace rotorlab
