#include "core/control/mixer.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rotorlab {
namespace {

// The interval of collective levels s for which a + s u stays within [lo, hi] per rotor.
void feasible_levels(const Eigen::Vector4d& a, const Eigen::Vector4d& u, double lo, double hi, double& s_min,
                     double& s_max) {
  s_min = -INFINITY;
  s_max = INFINITY;
  for (int i = 0; i < 4; ++i) {
    s_min = std::max(s_min, (lo - a[i]) / u[i]);
    s_max = std::min(s_max, (hi - a[i]) / u[i]);
  }
}

}  // namespace

Mixer::Mixer(const QuadrotorModel& model) : model_(model) {
  for (int r = 0; r < kRotors; ++r) {
    const auto& g = model.rotors[r];
    allocation_(0, r) = g.thrust_direction.z();
    allocation_.block<3, 1>(1, r) = g.position.cross(g.thrust_direction) + model.torque_constant * g.torque_direction;
  }
  Eigen::FullPivLU<Eigen::Matrix4d> lu(allocation_);
  if (!lu.isInvertible()) throw std::invalid_argument("mixer: the airframe's rotors cannot produce every wrench");
  inverse_ = lu.inverse();
  for (int r = 0; r < kRotors; ++r)
    if (!(inverse_(r, 0) > 0))
      throw std::invalid_argument("mixer: collective thrust needs every rotor to push along body z");
  thrust_min_ = model.thrust(model.rpm_min);
  thrust_max_ = model.thrust(model.rpm_max);
}

Eigen::Vector4d Mixer::rotor_thrusts(double thrust, const Eigen::Vector3d& torque) const {
  const Eigen::Vector4d u = inverse_.col(0);
  Eigen::Vector4d tilt = inverse_.middleCols<2>(1) * torque.head<2>();
  double s_min, s_max;
  feasible_levels(tilt, u, thrust_min_, thrust_max_, s_min, s_max);
  if (s_min > s_max) {
    // Scale the roll and pitch torque down until some collective level fits (bisection).
    double lo = 0, hi = 1;
    for (int k = 0; k < 30; ++k) {
      const double mid = (lo + hi) / 2;
      feasible_levels(mid * tilt, u, thrust_min_, thrust_max_, s_min, s_max);
      (s_min <= s_max ? lo : hi) = mid;
    }
    tilt *= lo;
    feasible_levels(tilt, u, thrust_min_, thrust_max_, s_min, s_max);
  }
  const Eigen::Vector4d f = tilt + std::clamp(thrust, s_min, s_max) * u;
  // Yaw last, as much of it as the remaining range of every rotor allows.
  const Eigen::Vector4d yaw = inverse_.col(3) * torque.z();
  double share = 1;
  for (int i = 0; i < 4; ++i) {
    if (yaw[i] > 0) share = std::min(share, std::max(thrust_max_ - f[i], 0.0) / yaw[i]);
    if (yaw[i] < 0) share = std::min(share, std::min(thrust_min_ - f[i], 0.0) / yaw[i]);
  }
  return f + share * yaw;
}

double Mixer::rpm_for_thrust(double f) const {
  const double k0 = model_.thrust_curve[0], k1 = model_.thrust_curve[1], k2 = model_.thrust_curve[2];
  const double w = k2 != 0 ? (-k1 + std::sqrt(std::max(k1 * k1 - 4 * k2 * (k0 - f), 0.0))) / (2 * k2) : (f - k0) / k1;
  return std::clamp(w, model_.rpm_min, model_.rpm_max);
}

Eigen::Vector4d Mixer::rpm(double thrust, const Eigen::Vector3d& torque) const {
  const Eigen::Vector4d f = rotor_thrusts(thrust, torque);
  Eigen::Vector4d w;
  for (int r = 0; r < kRotors; ++r) w[r] = rpm_for_thrust(f[r]);
  return w;
}

void Mixer::actions(const Eigen::Vector4d& rpm, float action[4]) const {
  for (int r = 0; r < kRotors; ++r) action[r] = static_cast<float>(model_.action_for_rpm(rpm[r]));
}

Eigen::Vector4d Mixer::wrench(const Eigen::Vector4d& rpm) const {
  Eigen::Vector4d f;
  for (int r = 0; r < kRotors; ++r) f[r] = model_.thrust(rpm[r]);
  return allocation_ * f;
}

}  // namespace rotorlab
