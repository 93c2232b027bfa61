#pragma once
// The initial-state distribution and per-episode disturbances (reference §2).
#include <optional>

#include "core/mdp/mdp_config.hpp"
#include "core/sim/quadrotor_model.hpp"
#include "core/sim/quadrotor_state.hpp"
#include "core/util/random.hpp"

namespace rotorlab {

struct EpisodeStart {
  QuadrotorState<float> state;
  Disturbance<float> disturbance;
  // Drawn with MdpConfig::random_observation_delay; otherwise the config's fixed delay.
  std::optional<ObservationDelay> delay;
};

// With probability `guidance` the drone starts level at the origin; otherwise at a
// uniform position with a uniformly random attitude of rotation angle at most
// `initial_max_angle`. Velocities, rotor speeds (mid-range, the state that action 0
// commands) and disturbances are sampled in both cases, and last the episode's observation
// delay where it is random (so runs without it keep their random streams).
EpisodeStart sample_episode_start(const QuadrotorModel& model, const MdpConfig& config, Rng& rng);

// How many steps a sampled episode may run before it is truncated: episode_steps, or with
// short training episodes (MdpConfig::short_episode_steps) mostly that shorter length. Draws
// nothing without them, so the paper's random streams are unchanged.
int sample_episode_steps(const MdpConfig& config, Rng& rng);

}  // namespace rotorlab
