#pragma once
// Brescianini, Hehn and D'Andrea's nonlinear quadrocopter controller (gains:
// NonlinearGains). Position: the reference acceleration plus the error terms of a
// second-order system with the given time constant and damping. Attitude: the error
// quaternion split into a tilt and a yaw part, each turned into a body rate by its own
// time constant, so the thrust direction is corrected first. Rates: first-order loops
// whose torque includes w x J w. The collective acceleration is limited to a range.
#include "core/control/controller.hpp"
#include "core/control/controller_gains.hpp"
#include "core/control/mixer.hpp"

namespace rotorlab {

class NonlinearController : public Controller {
 public:
  NonlinearController(const QuadrotorModel& model, const NonlinearGains& gains);
  void reset() override {}
  void act(const float* observation, const TrajectoryPoint& reference, float action[4]) override;

 private:
  NonlinearGains gains_;
  Mixer mixer_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d gravity_;
  double mass_;
};

}  // namespace rotorlab
