#pragma once
// Incremental nonlinear dynamic inversion for the attitude (Smeur, de Croon and Chu;
// gains: IndiGains). The rate loop commands an angular acceleration; the torque sent is
// the torque the rotors are estimated to give now plus the inertia times the gap between
// the commanded and the measured angular acceleration. The rotors are not measured:
// their speeds come from the first-order model of reference §1 driven by the commands,
// and gyro and rotor torque pass through the same low-pass filter. Unmodelled torques
// (disturbances) drop out because they are in the measured angular acceleration.
#include "core/control/controller.hpp"
#include "core/control/controller_gains.hpp"
#include "core/control/low_pass_filter.hpp"
#include "core/control/mixer.hpp"

namespace rotorlab {

class IndiController : public Controller {
 public:
  IndiController(const QuadrotorModel& model, const IndiGains& gains);
  void reset() override;
  void act(const float* observation, const TrajectoryPoint& reference, float action[4]) override;

 private:
  IndiGains gains_;
  Mixer mixer_;
  Eigen::Matrix3d inertia_;
  Eigen::Vector3d gravity_;
  double mass_, dt_;
  double rotor_response_;        // per-step fraction of the way a rotor goes to its setpoint
  double initial_rpm_;           // the speed every flight starts from (action 0)
  Eigen::Vector4d rotor_model_;  // estimated rotor speeds, RPM
  Eigen::Vector4d command_;      // last commanded speeds, RPM
  LowPassFilter gyro_filter_, torque_filter_;
  Eigen::Vector3d previous_rate_;
  bool first_ = true;
};

}  // namespace rotorlab
