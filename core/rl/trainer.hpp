#pragma once
// The interface between a training algorithm and everything that drives one (TrainingRun,
// checkpoints, policy export, the browser's session, the command line): a trainer takes
// environment steps and learns as it goes, deploys a deterministic policy, and hands its
// whole state to checkpoints as named sections. make_trainer builds the algorithm the
// configuration names; an algorithm is its own files, one case in make_trainer and its
// configuration section, and nothing above this interface changes for it.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/mdp/curriculum.hpp"
#include "core/nn/mlp.hpp"
#include "core/rl/replay_buffer.hpp"
#include "core/rl/training_config.hpp"
#include "core/rl/worker_thread.hpp"
#include "core/sim/quadrotor_model.hpp"

namespace rotorlab {

// Thrown by Trainer::run at the update where a loss or a network's weights stop being
// finite: training cannot recover from there, and the message names the setting to look at.
struct TrainingDiverged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Whether every weight and bias of `net` is a finite number.
bool all_finite(const nn::Mlp<float>& net);

// Where the time of run() went, in seconds (curriculum: advancing it and recalculating
// the stored rewards).
struct TrainingTiming {
  double simulation = 0, action_inference = 0, critic_updates = 0, actor_updates = 0, curriculum = 0;
};
using TimingClock = std::chrono::steady_clock;
inline double seconds_since(TimingClock::time_point t) {
  return std::chrono::duration<double>(TimingClock::now() - t).count();
}

// What run() computed in this process (not carried by checkpoints, like the timing): the
// exploring actor's actions, the critic updates (all critics) and actor updates, and
// their matrix-product FLOPs (nn/flop_count.hpp), for the run's achieved GFLOP/s.
struct TrainingWork {
  int64_t actions = 0, critic_updates = 0, actor_updates = 0;
  double flops = 0;
};

class Trainer {
 public:
  virtual ~Trainer() = default;

  // Takes up to n environment steps (stops at the configuration's total steps); returns
  // the steps taken. Throws TrainingDiverged (then and on every later call) once training
  // has diverged.
  virtual int64_t run(int64_t n) = 0;
  virtual int64_t step() const = 0;
  bool finished() const { return step() >= config().total_steps; }

  // What this run was built from (model, MDP, hyperparameters, seed), and parts of it.
  virtual const TrainingConfig& config() const = 0;
  const MdpConfig& mdp() const { return config().mdp; }
  uint64_t seed() const { return config().seed; }
  virtual const QuadrotorModel& model() const = 0;
  virtual const Curriculum& curriculum() const = 0;

  // The deployed policy: what evaluations fly and the firmware header holds.
  virtual const nn::Mlp<float>& policy() const = 0;
  // The deployed policy on a batch of observations (actor dim x n, column-major).
  virtual void act(const float* observations, int n, float* actions) const = 0;
  // The actor's current observation (e.g. as the exported header's test input).
  virtual const std::vector<float>& observation() const = 0;
  // Whether every network it holds is finite: a checkpoint of a diverged run is refused.
  virtual bool finite() const = 0;

  virtual const TrainingTiming& timing() const = 0;
  virtual const TrainingWork& work() const = 0;
  // The helper thread of the updates (enabled with threads = 2), idle between
  // calls to run(): evaluations of the run may borrow it.
  virtual WorkerThread& helper() = 0;

  // Every piece of mutable state, for checkpoints: visit(section, data, bytes) is called in
  // a fixed order, the same for saving and loading, so a loaded run continues bit for bit.
  // Consecutive pieces under one section name make one named section of the file (the
  // networks, each optimiser, the random streams, ...). `layout`: the replay buffer's.
  using StateVisitor = std::function<void(const char* section, void* data, size_t bytes)>;
  void for_each_state(const StateVisitor& visit, ReplayBuffer::Layout layout = ReplayBuffer::Layout::written) {
    visit_state(visit, layout);
  }

 protected:
  virtual void visit_state(const StateVisitor& visit, ReplayBuffer::Layout layout) = 0;
};

// The trainer of the configuration's algorithm (TD3, td3.hpp; SAC, sac.hpp), ready to run.
std::unique_ptr<Trainer> make_trainer(const TrainingConfig& config);

}  // namespace rotorlab
