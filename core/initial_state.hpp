#pragma once
// The initial-state distribution and per-episode disturbances (reference §2).
#include "core/mdp_config.hpp"
#include "core/quadrotor_model.hpp"
#include "core/quadrotor_state.hpp"
#include "core/random.hpp"

namespace rotorlab {

struct EpisodeStart {
  QuadrotorState<float> state;
  Disturbance<float> disturbance;
};

// With probability `guidance` the drone starts level at the origin; otherwise at a
// uniform position with a uniformly random attitude of rotation angle at most
// `initial_max_angle`. Velocities, rotor speeds (mid-range, the state that action 0
// commands) and disturbances are sampled in both cases.
EpisodeStart sample_episode_start(const QuadrotorModel& model, const MdpConfig& config, Rng& rng);

}  // namespace rotorlab
