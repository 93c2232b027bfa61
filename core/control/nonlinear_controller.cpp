#include "core/control/nonlinear_controller.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/control/attitude_target.hpp"

namespace rotorlab {
namespace {

// No tilt limit of its own: the collective range bounds the thrust instead.
constexpr double kUnlimitedTilt = 1.55;

}  // namespace

NonlinearController::NonlinearController(const QuadrotorModel& model, const NonlinearGains& gains)
    : gains_(gains), mixer_(model), inertia_(model.inertia), gravity_(model.gravity), mass_(model.mass) {}

void NonlinearController::act(const float* observation, const TrajectoryPoint& reference, float action[4]) {
  const MeasuredState s = measured_state(observation);
  const NonlinearGains& g = gains_;
  const Eigen::Vector3d tau(g.position_time_constant_xy, g.position_time_constant_xy, g.position_time_constant_z),
      zeta(g.position_damping_xy, g.position_damping_xy, g.position_damping_z);
  const Eigen::Vector3d acceleration =
      reference.acceleration +
      (2 * zeta.cwiseQuotient(tau)).cwiseProduct(reference.velocity - s.velocity) +
      tau.cwiseProduct(tau).cwiseInverse().cwiseProduct(reference.position - s.position);
  const AttitudeTarget target = attitude_for_acceleration(acceleration, gravity_, kUnlimitedTilt);
  const double collective = std::clamp(target.specific_force.norm(), g.collective_min, g.collective_max);

  // Error quaternion in the body frame, q_e = q^-1 q_d = q_tilt (x) q_yaw.
  const Eigen::Quaterniond q = Eigen::Quaterniond(s.rotation).normalized();
  const Eigen::Quaterniond e = q.conjugate() * Eigen::Quaterniond(target.rotation);
  const double n = std::sqrt(e.w() * e.w() + e.z() * e.z());
  // The tilt part does not change with the quaternion's sign; the yaw part takes the
  // shorter way round.
  const double sign = e.w() >= 0 ? 1.0 : -1.0;
  Eigen::Vector3d desired_rate;
  if (n > 1e-9) {
    desired_rate.x() = 2 / g.tilt_time_constant * (e.w() * e.x() - e.y() * e.z()) / n;
    desired_rate.y() = 2 / g.tilt_time_constant * (e.w() * e.y() + e.x() * e.z()) / n;
    desired_rate.z() = 2 / g.yaw_time_constant * sign * e.z() / n;
  } else {  // upside down relative to the target: any tilt axis will do
    desired_rate = Eigen::Vector3d(2 / g.tilt_time_constant, 0, 0);
  }
  const Eigen::Vector3d rate_time_constant(g.rate_time_constant_roll_pitch, g.rate_time_constant_roll_pitch,
                                           g.rate_time_constant_yaw);
  const Eigen::Vector3d angular_acceleration = (desired_rate - s.angular_velocity).cwiseQuotient(rate_time_constant);
  const Eigen::Vector3d torque = inertia_ * angular_acceleration + s.angular_velocity.cross(inertia_ * s.angular_velocity);
  mixer_.actions(mixer_.rpm(mass_ * collective, torque), action);
}

}  // namespace rotorlab
