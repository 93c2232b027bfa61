#pragma once
// The geometric tracking controller of Mellinger and Kumar (gains: GeometricGains):
// desired force from PD(+I) on position plus the reference acceleration, the body
// axes that point thrust along it, desired body rates from the reference jerk, and
// torques from the attitude and rate errors on SO(3). With lee_se3 it is Lee, Leok and
// McClamroch's form, which adds the gyroscopic term w x J w.
#include "core/control/controller.hpp"
#include "core/control/controller_gains.hpp"
#include "core/control/mixer.hpp"

namespace rotorlab {

class GeometricController : public Controller {
 public:
  GeometricController(const QuadrotorModel& model, const GeometricGains& gains);
  void reset() override;
  void act(const float* observation, const TrajectoryPoint& reference, float action[4]) override;

 private:
  GeometricGains gains_;
  Mixer mixer_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d gravity_;
  double mass_, dt_;
  Eigen::Vector3d position_integral_;
};

}  // namespace rotorlab
