#include "core/control/attitude_target.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace rotorlab {

AttitudeTarget attitude_for_acceleration(const Eigen::Vector3d& acceleration, const Eigen::Vector3d& gravity,
                                         double max_tilt) {
  Eigen::Vector3d f = acceleration - gravity;
  f.z() = std::max(f.z(), 0.1 * gravity.norm());
  const double horizontal = f.head<2>().norm(), reach = f.z() * std::tan(max_tilt);
  if (horizontal > reach) f.head<2>() *= reach / horizontal;
  AttitudeTarget t;
  t.specific_force = f;
  const Eigen::Vector3d z = f.normalized();
  const Eigen::Vector3d y = z.cross(Eigen::Vector3d::UnitX()).normalized();  // heading x: yaw 0
  t.rotation.col(0) = y.cross(z);
  t.rotation.col(1) = y;
  t.rotation.col(2) = z;
  return t;
}

Eigen::Vector3d rotation_error(const Eigen::Matrix3d& desired, const Eigen::Matrix3d& actual) {
  const Eigen::Matrix3d e = desired.transpose() * actual - actual.transpose() * desired;
  return 0.5 * Eigen::Vector3d(e(2, 1), e(0, 2), e(1, 0));
}

}  // namespace rotorlab
