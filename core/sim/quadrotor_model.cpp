#include "core/sim/quadrotor_model.hpp"

#include "core/sim/model_presets.hpp"

#include <cmath>
#include <stdexcept>

namespace rotorlab {

QuadrotorModel crazyflie_model() {
  static const QuadrotorModel model = model_preset("crazyflie");  // parsed once
  return model;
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

double hover_action(const QuadrotorModel& model) { return model.action_for_rpm(hover_rpm(model)); }

}  // namespace rotorlab
