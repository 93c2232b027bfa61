#include "core/control/pid_controller.hpp"

#include <algorithm>
#include <cmath>

#include "core/control/attitude_target.hpp"

namespace rotorlab {
namespace {

// Roll, pitch, yaw (Z-Y-X Euler angles) of a body-to-world rotation.
Eigen::Vector3d euler_angles(const Eigen::Matrix3d& r) {
  return {std::atan2(r(2, 1), r(2, 2)), -std::asin(std::clamp(r(2, 0), -1.0, 1.0)), std::atan2(r(1, 0), r(0, 0))};
}

}  // namespace

PidController::PidController(const QuadrotorModel& model, const PidGains& gains)
    : gains_(gains), mixer_(model), inertia_(model.inertia), gravity_(model.gravity), mass_(model.mass), dt_(model.dt) {
  reset();
}

void PidController::reset() {
  velocity_integral_.setZero();
  rate_integral_.setZero();
  previous_rate_.setZero();
  first_ = true;
}

void PidController::act(const float* observation, const TrajectoryPoint& reference, float action[4]) {
  const MeasuredState s = measured_state(observation);
  const PidGains& g = gains_;
  const Eigen::Vector3d kp(g.position_xy, g.position_xy, g.position_z), kv(g.velocity_xy, g.velocity_xy, g.velocity_z),
      ki(g.velocity_integral_xy, g.velocity_integral_xy, g.velocity_integral_z);

  const Eigen::Vector3d velocity_setpoint = reference.velocity + kp.cwiseProduct(reference.position - s.position);
  const Eigen::Vector3d velocity_error = velocity_setpoint - s.velocity;
  velocity_integral_ += velocity_error * dt_;
  for (int i = 0; i < 3; ++i)  // anti-windup: the integral's share of the acceleration is bounded
    if (ki[i] > 0) velocity_integral_[i] = std::clamp(velocity_integral_[i], -g.integral_limit / ki[i], g.integral_limit / ki[i]);
  const Eigen::Vector3d acceleration = kv.cwiseProduct(velocity_error) + ki.cwiseProduct(velocity_integral_);
  const AttitudeTarget target = attitude_for_acceleration(acceleration, gravity_, g.max_tilt);

  const Eigen::Vector3d desired = euler_angles(target.rotation), actual = euler_angles(s.rotation);
  Eigen::Vector3d angle_error = desired - actual;
  angle_error.z() = std::remainder(angle_error.z(), 2 * M_PI);
  const Eigen::Vector3d rate_setpoint(g.attitude_roll_pitch * angle_error.x(), g.attitude_roll_pitch * angle_error.y(),
                                      g.attitude_yaw * angle_error.z());
  const Eigen::Vector3d rate_error = rate_setpoint - s.angular_velocity;
  rate_integral_ += rate_error.head<2>() * dt_;
  // Derivative on the measurement: a setpoint jump does not kick the rotors.
  const Eigen::Vector3d rate_change = first_ ? Eigen::Vector3d::Zero() : Eigen::Vector3d((s.angular_velocity - previous_rate_) / dt_);
  previous_rate_ = s.angular_velocity;
  first_ = false;
  Eigen::Vector3d angular_acceleration;
  angular_acceleration.head<2>() = g.rate_roll_pitch * rate_error.head<2>() +
                                   g.rate_integral_roll_pitch * rate_integral_ -
                                   g.rate_derivative_roll_pitch * rate_change.head<2>();
  angular_acceleration.z() = g.rate_yaw * rate_error.z();

  const double thrust = mass_ * target.specific_force.dot(s.rotation.col(2));
  mixer_.actions(mixer_.rpm(thrust, inertia_ * angular_acceleration), action);
}

}  // namespace rotorlab
