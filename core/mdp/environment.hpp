#pragma once
// One Crazyflie environment: the paper's MDP around the simulator (reference §2).
// The caller owns the Rng and passes it in, so the trainer controls every random draw.
#include <functional>
#include <vector>

#include "core/mdp/initial_state.hpp"
#include "core/mdp/mdp_config.hpp"
#include "core/mdp/model_randomisation.hpp"
#include "core/sim/quadrotor_dynamics.hpp"
#include "core/sim/quadrotor_model.hpp"
#include "core/util/random.hpp"

namespace rotorlab {

struct StepResult {
  float reward;
  bool terminated;  // left the position box: no bootstrapping
  bool truncated;   // reached the episode length: bootstraps
};

class Environment {
 public:
  Environment(const QuadrotorModel& model, const MdpConfig& config);

  // The configuration resolved for the model (mdp_for_model.hpp).
  const MdpConfig& config() const { return config_; }
  // The nominal model; with randomisation, the episode flies `episode_model()`.
  const QuadrotorModel& model() const { return model_; }
  const QuadrotorModel& episode_model() const { return episode_model_; }
  int actor_observation_dim() const { return config_.actor_observation_dim(); }
  int critic_observation_dim() const { return config_.critic_observation_dim(); }

  // Samples a new episode start (and, with randomisation, the episode's model); the action
  // history is filled with the normalised initial rotor speed.
  void reset(Rng& rng);
  // Starts an episode from a given state and disturbance (simulate, tests, tracking), on
  // the model of the last draw (the nominal one without randomisation).
  void reset(const EpisodeStart& start);

  // Actor observation (noisy when configured, shifted by the integral action when
  // configured) and, if `critic` is not null, the critic's observation of the same
  // instant (write_critic_observation: the same noisy vector when not asymmetric).
  void observe(float* actor, float* critic, Rng& rng) const;
  // The privileged values of this instant (MdpConfig::privileged_observation_dim()),
  // whatever the critic sees: what the replay buffer stores.
  void write_privileged(float* out) const;

  // Applies the action (clamped to [-1, 1]); the reward is computed from the state
  // before the step with the given weights.
  StepResult step(const float action[4], const RewardWeights& weights);

  const QuadrotorState<float>& state() const { return state_; }
  const Disturbance<float>& disturbance() const { return disturbance_; }
  // Replaces the disturbance from the next step on (a live flight's push: a gust or a spin
  // for a few steps, then back to none), leaving the rest of the episode as it is.
  void set_disturbance(const Disturbance<float>& d) { disturbance_ = d; }
  // The integral action's position shift (zero without it), position_integral.hpp.
  const float* integral_shift() const { return integral_shift_; }
  int steps() const { return steps_; }
  // Where this episode is truncated: episode_steps, or a short training episode's length.
  int episode_limit() const { return episode_limit_; }
  // The action history oldest first, action_history x 4 values.
  const float* action_history() const { return history_.data() + (head_ + 1) * 4; }

  // The mutable episode state, for checkpoints (see Td3::for_each_state).
  void for_each_state(const std::function<void(void*, size_t)>& visit);

 private:
  void push_history(const float action[4]);
  // With a late observation: this instant's state part (p + s, R, v, w) into the ring.
  void record_state_observation();

  QuadrotorModel model_;
  MdpConfig config_;
  ModelFactors spreads_, factors_;  // randomisation: the spreads and this episode's draw
  QuadrotorModel episode_model_;    // model_ with factors_ applied
  DynamicsConstants<float> constants_;
  QuadrotorState<float> state_{};
  Disturbance<float> disturbance_{};
  float integral_shift_[3] = {0, 0, 0};
  int steps_ = 0, episode_limit_ = 0;
  float noise_std_[18];
  // Ring buffer written twice (slots k and k + N_H) so the last N_H actions are always
  // one contiguous window: observing copies once and nothing is shifted.
  std::vector<float> history_;
  int head_ = 0;
  // With a late observation: the state part of the last (largest delay + 1) instants,
  // 18 values each, the newest in slot delayed_head_ (empty without a delay).
  std::vector<float> delayed_;
  int delayed_head_ = 0;
  ObservationDelay delay_;  // this episode's
};

}  // namespace rotorlab
