#pragma once
// TD3 for the paper's Crazyflie MDP (reference §3), readable top to bottom:
//   Td3Config  - every hyperparameter, defaults = the reference training configuration
//   Td3        - networks, optimisers, replay buffer, environment and the loop:
//                run(n) takes n environment steps, training as it goes.
// Twin critics see the privileged observation (asymmetric actor-critic); each critic
// samples its own batch and the two critic updates run on two threads. The actor is
// updated every second critic update (policy delay), targets by Polyak averaging.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/mdp/curriculum.hpp"
#include "core/mdp/environment.hpp"
#include "core/nn/adam.hpp"
#include "core/nn/mlp.hpp"
#include "core/rl/replay_buffer.hpp"
#include "core/rl/worker_thread.hpp"

namespace rotorlab {

struct Td3Config {
  int hidden_units = 64;  // two hidden layers for actor and critics
  nn::Activation activation = nn::Activation::fast_tanh;  // or exact tanh
  nn::AdamConfig actor_optimizer{};   // lr 1e-3, betas 0.9/0.999, eps 1e-8, wd 1e-4
  nn::AdamConfig critic_optimizer{};
  int batch_size = 256;
  float gamma = 0.99f;
  float polyak = 0.995f;
  int critic_interval = 10;  // env steps between critic updates (sheet: 20)
  int actor_interval = 20;   // policy delay
  float target_noise = 0.2f;  // target policy smoothing (sheet: 0.5)
  float target_noise_clip = 0.5f;
  float exploration_noise = 0.1f;  // (sheet: 0.5)
  float exploration_decay = 0.9f;  // applied every decay interval from decay start
  int64_t exploration_decay_start = 500000;
  int64_t exploration_decay_interval = 100000;
  int64_t critic_warmup = 15000;
  int64_t actor_warmup = 30000;
  int64_t total_steps = 300001;  // also the replay capacity in transitions
  bool parallel_critics = true;  // update the twin critics on two threads
  // The trained policy (evaluated, exported, flown) is the Polyak average of the actor
  // that TD3 keeps as its target actor, an average over its last ~1/(1 - polyak) updates;
  // false: the online actor, as the reference deploys it. Training is the same either way.
  bool deploy_polyak_actor = true;

  // The supplementary parameter sheet's values where they differ from the configuration.
  static Td3Config parameter_sheet() {
    Td3Config c;
    c.critic_interval = 20;
    c.target_noise = 0.5f;
    c.exploration_noise = 0.5f;
    return c;
  }
};

// Where the time of run() went, in seconds.
struct Td3Timing {
  double simulation = 0, action_inference = 0, critic_updates = 0, actor_updates = 0, bookkeeping = 0;
};

class Td3 {
 public:
  Td3(const QuadrotorModel& model, const MdpConfig& mdp, const Td3Config& config, uint64_t seed);
  ~Td3();

  // Takes up to n environment steps (stops at total_steps); returns steps taken.
  int64_t run(int64_t n);
  bool finished() const { return step_ >= config_.total_steps; }
  int64_t step() const { return step_; }

  // The trained policy (see Td3Config::deploy_polyak_actor) and the networks behind it.
  const nn::Mlp<float>& policy() const { return config_.deploy_polyak_actor ? actor_target_ : actor_; }
  const nn::Mlp<float>& actor() const { return actor_; }
  const nn::Mlp<float>& actor_target() const { return actor_target_; }
  const MdpConfig& mdp() const { return mdp_; }
  const Td3Config& config() const { return config_; }
  const QuadrotorModel& model() const { return env_.model(); }
  uint64_t seed() const { return seed_; }
  const Curriculum& curriculum() const { return curriculum_; }
  float exploration_noise() const { return exploration_sigma_; }
  const ReplayBuffer& replay_buffer() const { return buffer_; }
  const Td3Timing& timing() const { return timing_; }
  // The actor's current observation (e.g. as the exported header's test input).
  const std::vector<float>& observation() const { return observation_; }
  // The trained policy, deterministic, on a batch of observations (actor dim x n, column-major).
  void act(const float* observations, int n, float* actions) const;

  // Every piece of mutable state, for checkpoints: visit(data, bytes) is called in a fixed
  // order, the same for saving and loading, so a loaded run continues bit for bit.
  void for_each_state(const std::function<void(void*, size_t)>& visit);

 private:
  struct CriticWorker;
  struct ActorHalf;
  void reset_episode();
  void update_critics();
  void update_actor();
  void observe();

  MdpConfig mdp_;
  Td3Config config_;
  uint64_t seed_;
  int critic_input_dim_;
  Environment env_;
  Curriculum curriculum_;
  ReplayBuffer buffer_;

  nn::Mlp<float> actor_, actor_target_;
  nn::Mlp<float> critics_[2], critic_targets_[2];
  nn::Adam<float> actor_optimizer_, critic_optimizers_[2];

  Rng env_rng_, exploration_rng_, actor_batch_rng_;
  std::unique_ptr<CriticWorker> critic_workers_[2];
  WorkerThread worker_;

  // Acting.
  mutable nn::MlpWorkspace<float> act_workspace_;
  std::vector<float> observation_, privileged_;
  bool episode_over_ = true;
  // Actor update: the batch in two halves, one per thread, gradients summed.
  std::unique_ptr<ActorHalf> actor_halves_[2];
  std::vector<int64_t> actor_indices_;

  int64_t step_ = 0;
  float exploration_sigma_;
  Td3Timing timing_;
};

}  // namespace rotorlab
