#pragma once
// The step every classical position controller shares: a desired acceleration becomes
// a thrust vector and the attitude that points the body z axis along it (yaw 0), and
// the attitude error on SO(3) that the geometric and INDI controllers act on.
#include <Eigen/Core>

namespace rotorlab {

struct AttitudeTarget {
  Eigen::Vector3d specific_force;  // world, m/s^2: thrust per unit mass to apply
  Eigen::Matrix3d rotation;        // desired body to world
};

// `gravity` is the world gravity vector (z up: (0, 0, -9.81)). The rotors only push, so
// the vertical part of the specific force is kept at least a tenth of gravity's, and the
// horizontal part is shortened until the tilt is at most `max_tilt` rad.
AttitudeTarget attitude_for_acceleration(const Eigen::Vector3d& acceleration, const Eigen::Vector3d& gravity,
                                         double max_tilt);

// e_R = vee(R_d^T R - R^T R_d) / 2, body frame: zero when aligned.
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& desired, const Eigen::Matrix3d& actual);

}  // namespace rotorlab
