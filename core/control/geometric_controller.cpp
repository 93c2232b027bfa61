#include "core/control/geometric_controller.hpp"

#include <Eigen/Geometry>
#include <algorithm>

#include "core/control/attitude_target.hpp"

namespace rotorlab {

GeometricController::GeometricController(const QuadrotorModel& model, const GeometricGains& gains)
    : gains_(gains), mixer_(model), inertia_(model.inertia), gravity_(model.gravity), mass_(model.mass), dt_(model.dt) {
  reset();
}

void GeometricController::reset() { position_integral_.setZero(); }

void GeometricController::act(const float* observation, const TrajectoryPoint& reference, float action[4]) {
  const MeasuredState s = measured_state(observation);
  const GeometricGains& g = gains_;
  const Eigen::Vector3d kp(g.position_xy, g.position_xy, g.position_z), kv(g.velocity_xy, g.velocity_xy, g.velocity_z),
      ki(g.position_integral_xy, g.position_integral_xy, g.position_integral_z);

  const Eigen::Vector3d position_error = s.position - reference.position;
  const Eigen::Vector3d velocity_error = s.velocity - reference.velocity;
  position_integral_ += position_error * dt_;
  for (int i = 0; i < 3; ++i)
    if (ki[i] > 0) position_integral_[i] = std::clamp(position_integral_[i], -g.integral_limit / ki[i], g.integral_limit / ki[i]);
  const Eigen::Vector3d acceleration = reference.acceleration - kp.cwiseProduct(position_error) -
                                       kv.cwiseProduct(velocity_error) - ki.cwiseProduct(position_integral_);
  const AttitudeTarget target = attitude_for_acceleration(acceleration, gravity_, g.max_tilt);
  const Eigen::Matrix3d& rd = target.rotation;

  // Differentiating the thrust direction along the reference: the body rates that keep
  // the desired axes moving with the trajectory (yaw held, so no rate about z).
  const Eigen::Vector3d h = (reference.jerk - rd.col(2).dot(reference.jerk) * rd.col(2)) / target.specific_force.norm();
  const Eigen::Vector3d desired_rate(-h.dot(rd.col(1)), h.dot(rd.col(0)), 0);

  const Eigen::Vector3d attitude_error = rotation_error(rd, s.rotation);
  const Eigen::Vector3d rate_error = s.angular_velocity - s.rotation.transpose() * rd * desired_rate;
  const Eigen::Vector3d angular_acceleration(
      -g.attitude_roll_pitch * attitude_error.x() - g.rate_roll_pitch * rate_error.x(),
      -g.attitude_roll_pitch * attitude_error.y() - g.rate_roll_pitch * rate_error.y(),
      -g.attitude_yaw * attitude_error.z() - g.rate_yaw * rate_error.z());
  Eigen::Vector3d torque = inertia_ * angular_acceleration;
  if (g.lee_se3) torque += s.angular_velocity.cross(inertia_ * s.angular_velocity);

  const double thrust = mass_ * target.specific_force.dot(s.rotation.col(2));
  mixer_.actions(mixer_.rpm(thrust, torque), action);
}

}  // namespace rotorlab
