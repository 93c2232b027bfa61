#pragma once
// Episode starts the MDP tests share.
#include "core/mdp/initial_state.hpp"
#include "core/sim/quadrotor_model.hpp"

namespace rotorlab {

// Level, at rest, rotors at the model's hover speed, no disturbance, at (x, y, z).
inline EpisodeStart level_start(float x = 0, float y = 0, float z = 0, const QuadrotorModel& model = crazyflie_model()) {
  EpisodeStart e{};
  e.state.set(e.state.position(), {x, y, z});
  e.state.set(e.state.orientation(), {1, 0, 0, 0});
  const float rpm = static_cast<float>(hover_rpm(model));
  e.state.set(e.state.rpm(), {rpm, rpm, rpm, rpm});
  return e;
}

}  // namespace rotorlab
