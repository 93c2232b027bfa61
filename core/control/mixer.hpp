#pragma once
// From a wrench (collective thrust along body z, body torque) to the four rotor speed
// actions: the airframe's allocation matrix inverted, then each rotor's thrust through
// the inverse thrust curve to RPM and to the action that commands it. Used by all the
// classical controllers so they differ only in how they choose the wrench.
#include <Eigen/Core>

#include "core/sim/quadrotor_model.hpp"

namespace rotorlab {

class Mixer {
 public:
  explicit Mixer(const QuadrotorModel& model);

  // Per-rotor thrusts (N) that produce the wrench, within the rotors' thrust range. When
  // the wrench is out of reach the priorities are roll and pitch (a drone that loses its
  // tilt loses everything; a roll-pitch torque no collective level fits is scaled down
  // keeping its direction), then the collective thrust, then yaw (the Crazyflie's yaw
  // authority is small and yaw errors do not move it).
  Eigen::Vector4d rotor_thrusts(double thrust, const Eigen::Vector3d& torque) const;
  // Rotor speeds (RPM, within range) that give the wrench.
  Eigen::Vector4d rpm(double thrust, const Eigen::Vector3d& torque) const;
  // The actions in [-1, 1] that command those speeds.
  void actions(const Eigen::Vector4d& rpm, float action[4]) const;
  // The wrench (thrust, torque x, y, z) that rotor speeds give.
  Eigen::Vector4d wrench(const Eigen::Vector4d& rpm) const;
  // Inverse thrust curve: the rotor speed (RPM) giving thrust f, within the RPM range.
  double rpm_for_thrust(double f) const;

 private:
  QuadrotorModel model_;
  Eigen::Matrix4d allocation_;  // wrench = allocation_ * rotor thrusts
  Eigen::Matrix4d inverse_;
  double thrust_min_, thrust_max_;
};

}  // namespace rotorlab
