#pragma once
// The cascaded PID baseline (gains: PidGains): position, velocity, attitude and body
// rate loops, each a P/PI/PID on the error of the one above, as in the Crazyflie's stock
// controller. No acceleration feedforward: the cascade only reacts to errors.
#include "core/control/controller.hpp"
#include "core/control/controller_gains.hpp"
#include "core/control/mixer.hpp"

namespace rotorlab {

class PidController : public Controller {
 public:
  PidController(const QuadrotorModel& model, const PidGains& gains);
  void reset() override;
  void act(const float* observation, const TrajectoryPoint& reference, float action[4]) override;

 private:
  PidGains gains_;
  Mixer mixer_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d gravity_;
  double mass_, dt_;
  Eigen::Vector3d velocity_integral_;
  Eigen::Vector2d rate_integral_;
  Eigen::Vector3d previous_rate_;
  bool first_ = true;
};

}  // namespace rotorlab
