#include "core/sim/quadrotor_model.hpp"

#include <cmath>
#include <stdexcept>

namespace rotorlab {

QuadrotorModel crazyflie_model() {
  QuadrotorModel m;
  m.name = "crazyflie";
  m.mass = 0.027;
  m.inertia = Eigen::Vector3d(3.85e-6, 3.85e-6, 5.9675e-6).asDiagonal();
  m.gravity = Eigen::Vector3d(0, 0, -9.81);
  const double arm = 0.028;
  const double xs[kRotors] = {+arm, -arm, -arm, +arm};
  const double ys[kRotors] = {-arm, -arm, +arm, +arm};
  const double yaw[kRotors] = {-1, +1, -1, +1};
  for (int i = 0; i < kRotors; ++i) {
    m.rotors[i].position = Eigen::Vector3d(xs[i], ys[i], 0);
    m.rotors[i].thrust_direction = Eigen::Vector3d(0, 0, 1);
    m.rotors[i].torque_direction = Eigen::Vector3d(0, 0, yaw[i]);
  }
  m.thrust_curve = {0.0, 0.0, 3.16e-10};
  m.torque_constant = 0.005964552;
  m.rpm_min = 0;
  m.rpm_max = 21702;
  m.motor_time_constant = 0.15;
  m.dt = 0.01;
  return m;
}

double hover_rpm(const QuadrotorModel& model) {
  double lift_per_unit_thrust = 0;  // body-z share of the rotors' thrust, with the body level
  for (const auto& r : model.rotors) lift_per_unit_thrust += r.thrust_direction.z();
  const double f = model.mass * model.gravity.norm() / lift_per_unit_thrust;
  const auto& k = model.thrust_curve;
  // Positive root of K2 w^2 + K1 w + (K0 - f) = 0.
  if (k[2] == 0) return (f - k[0]) / k[1];
  return (-k[1] + std::sqrt(k[1] * k[1] - 4 * k[2] * (k[0] - f))) / (2 * k[2]);
}

}  // namespace rotorlab
