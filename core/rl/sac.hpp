#pragma once
// Soft actor-critic for the paper's Crazyflie MDP, readable top to bottom, on the
// experience every algorithm shares (experience.hpp); built from a TrainingConfig (its
// hyperparameters: SacConfig, sac_config.hpp).
// Twin critics see the privileged observation (asymmetric actor-critic, as TD3's) and
// regress on one batch towards the soft target r + gamma (min Q'(s', a') - alpha log pi(a'|s'))
// with a' drawn from the current policy; the actor is a tanh-squashed Gaussian
// (squashed_gaussian.hpp) that maximises min Q - alpha log pi; the temperature alpha is
// learned towards a target entropy. The soft targets and the actor's gradient are computed
// in two halves of the batch, one per thread (the noise drawn first, so the numbers are the
// same on one thread or two). It explores by sampling its policy and deploys the
// squashed mean: policy() is that deterministic network (the actor's layers with the
// means' rows, tanh after each), so the firmware header holds it as it holds TD3's.
#include <memory>
#include <string>
#include <vector>

#include "core/nn/adam.hpp"
#include "core/nn/mlp.hpp"
#include "core/rl/off_policy_trainer.hpp"
#include "core/rl/training_config.hpp"

namespace rotorlab {

class Sac final : public OffPolicyTrainer {
 public:
  explicit Sac(const TrainingConfig& config);
  ~Sac() override;

  int64_t run(int64_t n) override;
  const nn::Mlp<float>& policy() const override { return policy_; }
  void act(const float* observations, int n, float* actions) const override;
  bool finite() const override;

  // SAC's own: the stochastic actor (means and raw log stds) and the temperature.
  const nn::Mlp<float>& actor() const { return actor_; }
  float temperature() const { return std::exp(log_temperature_); }

 protected:
  void visit_state(const StateVisitor& visit, ReplayBuffer::Layout layout) override;

 private:
  struct Batch;
  struct Half;
  struct CriticLearner;
  void draw_batch(Eigen::MatrixXf& noise, Rng& noise_rng);
  void update_critics();
  void update_actor();
  void deploy();

  int critic_input_dim_;

  nn::Mlp<float> actor_, policy_;
  nn::Mlp<float> critics_[2], critic_targets_[2];
  nn::Adam<float> actor_optimizer_, critic_optimizers_[2];
  // log(alpha) and its Adam moments.
  float log_temperature_, temperature_m_ = 0, temperature_v_ = 0;
  int64_t temperature_steps_ = 0;

  Rng exploration_rng_, batch_rng_, target_rng_, actor_rng_;
  std::unique_ptr<Batch> batch_;
  std::unique_ptr<Half> halves_[2];  // the batch's two halves, one per thread
  std::unique_ptr<CriticLearner> learners_[2];
  mutable nn::MlpWorkspace<float> act_workspace_, policy_workspace_;
};

}  // namespace rotorlab
