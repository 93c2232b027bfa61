#pragma once
// Many environments stepped together, stored structure-of-arrays so the step loop runs
// across environments in vector registers. Observations are feature-major
// ([feature][env], stride = width()), the layout the networks take as a batch.
// Finished environments restart from a fresh sample at the end of step(); their
// results for that step stay readable in reward()/terminated()/truncated().
// One Rng per batch: use one batch per thread to use several cores.
#include <cstdint>
#include <vector>

#include "core/mdp/initial_state.hpp"
#include "core/mdp/mdp_config.hpp"
#include "core/sim/quadrotor_dynamics.hpp"
#include "core/util/random.hpp"

namespace rotorlab {

class BatchEnvironment {
 public:
  BatchEnvironment(const QuadrotorModel& model, const MdpConfig& config, int size, uint64_t seed,
                   uint64_t stream = 0);

  int size() const { return size_; }
  int width() const { return width_; }  // row stride of every feature-major array
  int actor_observation_dim() const { return config_.actor_observation_dim(); }
  const MdpConfig& config() const { return config_; }

  void reset_all();
  void reset(int env, const EpisodeStart& start);

  // actions: feature-major [4][width()]. Rewards use the state before the step.
  void step(const float* actions, const RewardWeights& weights);
  // step() in three parts, for a caller that spreads the lanes over threads: start_step
  // (the step's observation noise, drawn from the batch's one Rng); step_lanes for
  // disjoint ranges [begin, end) that cover [0, width()), each a multiple of kLaneBlock, at
  // once or in any order (dynamics, reward, termination and the lanes' next observation:
  // nothing shared between lanes, so a thread's lanes stay in its own cache); then
  // finish_step (restarts, which draw from the Rng in lane order). Together they are
  // step(), number for number.
  static constexpr int kLaneBlock = Pack::kWidth;
  void start_step();
  void step_lanes(const float* actions, const RewardWeights& weights, int begin, int end);
  void finish_step();

  const float* observation() const { return observation_.data(); }  // [actor dim][width()]
  const float* reward() const { return reward_.data(); }
  const uint8_t* terminated() const { return terminated_.data(); }
  const uint8_t* truncated() const { return truncated_.data(); }
  const int32_t* episode_step() const { return steps_.data(); }
  QuadrotorState<float> state(int env) const;

 private:
  // The lanes' observation after their dynamics: action history, late state, noise.
  void next_observation(const float* actions, int begin, int end);
  void take_late_observation(int begin, int end);
  void add_observation_noise(int begin, int end);
  void restart(int env);

  QuadrotorModel model_;
  MdpConfig config_;
  DynamicsConstants<float> constants_;
  int size_, width_;
  Rng rng_;
  std::vector<float> state_;        // [17][width]
  std::vector<float> disturbance_;  // [6][width]
  std::vector<float> integral_;     // [3][width], the integral action's shift (empty without it)
  std::vector<float> observation_;  // [actor dim][width]
  // With a late observation (MdpConfig::observation_delay): the state part (p + s, R, v, w)
  // of the last (largest delay + 1) steps, [slot][18][width], the newest in delayed_head_.
  std::vector<float> delayed_;
  int delayed_head_ = 0;
  std::vector<ObservationDelay> delays_;  // each lane's episode delay (with random delays only)
  std::vector<float> noise_;        // [18][width], scratch
  std::vector<float> worst_;        // [3][width], scratch: largest |p|, |v|, |w| component
  std::vector<float> reward_;
  std::vector<uint8_t> terminated_, truncated_;
  std::vector<int32_t> steps_, limit_;  // limit_: where each episode is truncated
};

}  // namespace rotorlab
