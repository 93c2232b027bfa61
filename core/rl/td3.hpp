#pragma once
// TD3 for the paper's Crazyflie MDP (reference §3), readable top to bottom: networks,
// optimisers, replay buffer, environment and the loop; run(n) takes n environment
// steps, training as it goes. Built from a TrainingConfig (its hyperparameters:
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

#include "core/mdp/curriculum.hpp"
#include "core/mdp/environment.hpp"
#include "core/nn/adam.hpp"
#include "core/nn/mlp.hpp"
#include "core/rl/replay_buffer.hpp"
#include "core/rl/training_config.hpp"
#include "core/rl/worker_thread.hpp"

namespace rotorlab {

// Thrown by Td3::run at the update where a loss or the actor's weights stop being finite:
// training cannot recover from there, and the message names the setting to look at.
struct TrainingDiverged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Whether every weight and bias of `net` is a finite number.
bool all_finite(const nn::Mlp<float>& net);

// Where the time of run() went, in seconds (curriculum: advancing it and recalculating
// the stored rewards).
struct Td3Timing {
  double simulation = 0, action_inference = 0, critic_updates = 0, actor_updates = 0, curriculum = 0;
};

// What run() computed in this process (not carried by checkpoints, like Td3Timing): the
// exploring actor's actions, the critic updates (both critics) and actor updates, and
// their matrix-product FLOPs (nn/flop_count.hpp), for the run's achieved GFLOP/s.
struct Td3Work {
  int64_t actions = 0, critic_updates = 0, actor_updates = 0;
  double flops = 0;
};

class Td3 {
 public:
  explicit Td3(const TrainingConfig& config);
  ~Td3();

  // Takes up to n environment steps (stops at total_steps); returns steps taken. Throws
  // TrainingDiverged (then and on every later call) once training has diverged.
  int64_t run(int64_t n);
  bool finished() const { return step_ >= config_.td3.total_steps; }
  int64_t step() const { return step_; }

  // The trained policy (see Td3Config::deploy_polyak_actor) and the networks behind it.
  const nn::Mlp<float>& policy() const { return config_.td3.deploy_polyak_actor ? actor_target_ : actor_; }
  const nn::Mlp<float>& actor() const { return actor_; }
  const nn::Mlp<float>& actor_target() const { return actor_target_; }
  // What this run was built from (model, MDP, hyperparameters, seed), and parts of it.
  const TrainingConfig& config() const { return config_; }
  const MdpConfig& mdp() const { return config_.mdp; }
  const QuadrotorModel& model() const { return env_.model(); }
  uint64_t seed() const { return config_.seed; }
  const Curriculum& curriculum() const { return curriculum_; }
  float exploration_noise() const { return exploration_sigma_; }
  const ReplayBuffer& replay_buffer() const { return buffer_; }
  const Td3Timing& timing() const { return timing_; }
  const Td3Work& work() const { return work_; }
  // The actor's current observation (e.g. as the exported header's test input).
  const std::vector<float>& observation() const { return observation_; }
  // The trained policy, deterministic, on a batch of observations (actor dim x n, column-major).
  void act(const float* observations, int n, float* actions) const;
  // The helper thread of the updates (enabled with parallel_critics), idle between calls
  // to run(): evaluations of the run may borrow it.
  WorkerThread& helper() { return worker_; }

  // Every piece of mutable state, for checkpoints: visit(section, data, bytes) is called in
  // a fixed order, the same for saving and loading, so a loaded run continues bit for bit.
  // Consecutive pieces under one section name make one named section of the file (the
  // networks, each optimiser, the random streams, ...). `layout`: the replay buffer's.
  using StateVisitor = std::function<void(const char* section, void* data, size_t bytes)>;
  void for_each_state(const StateVisitor& visit, ReplayBuffer::Layout layout = ReplayBuffer::Layout::written);

 private:
  struct CriticBatch;
  struct CriticWorker;
  struct ActorHalf;
  void reset_episode();
  void update_critics();
  void update_actor();
  void observe();
  [[noreturn]] void diverged(const std::string& what, const char* setting, double value);

  TrainingConfig config_;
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
  std::unique_ptr<CriticBatch> shared_batch_;  // the critics' batch when they share one

  // Acting.
  mutable nn::MlpWorkspace<float> act_workspace_;
  std::vector<float> observation_, privileged_;
  bool episode_over_ = true;
  // Actor update: the batch in two halves, one per thread, gradients summed.
  std::unique_ptr<ActorHalf> actor_halves_[2];
  std::vector<int64_t> actor_indices_;

  int64_t step_ = 0;
  float exploration_sigma_;
  std::string divergence_;  // why training diverged; empty while it is sound
  Td3Timing timing_;
  Td3Work work_;
};

}  // namespace rotorlab
