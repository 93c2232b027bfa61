#pragma once
// What every tracking controller is: given what the drone senses this step and where it
// should be, the four actions in [-1, 1] (rotor speed setpoints, reference §1) for the
// next step. The learned policy and the classical baselines all act through this, on the
// same (noisy) observation, so they fly the same model with the same noise and delay.
#include <Eigen/Core>

#include "core/control/trajectory.hpp"

namespace rotorlab {

// The state as sensed: the first 18 values of the actor observation (reference §2).
struct MeasuredState {
  Eigen::Vector3d position;          // world, m
  Eigen::Matrix3d rotation;          // body to world (noisy: not exactly orthonormal)
  Eigen::Vector3d velocity;          // world, m/s
  Eigen::Vector3d angular_velocity;  // body, rad/s
};

inline MeasuredState measured_state(const float* observation) {
  MeasuredState s;
  for (int i = 0; i < 3; ++i) {
    s.position[i] = observation[i];
    s.velocity[i] = observation[12 + i];
    s.angular_velocity[i] = observation[15 + i];
    for (int j = 0; j < 3; ++j) s.rotation(i, j) = observation[3 + 3 * i + j];
  }
  return s;
}

class Controller {
 public:
  virtual ~Controller() = default;
  // Forget integrators, filters and estimates: a new flight starts.
  virtual void reset() = 0;
  // `observation` is the environment's actor observation of this step (the 18 state
  // values, then the action history), `reference` the trajectory at this step's time.
  virtual void act(const float* observation, const TrajectoryPoint& reference, float action[4]) = 0;
};

}  // namespace rotorlab
