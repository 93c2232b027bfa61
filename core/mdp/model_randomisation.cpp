#include "core/mdp/model_randomisation.hpp"

#include <cmath>

namespace rotorlab {

ModelFactors randomisation_spreads(const RandomisationConfig& r) {
  return {r.mass, r.inertia, r.inertia, r.inertia, r.thrust_curve, r.torque_constant, r.motor_time_constant,
          r.rotor_position};
}

ModelFactors draw_model_factors(const ModelFactors& spreads, Rng& rng) {
  ModelFactors f;
  for (int i = 0; i < kRandomisedFactors; ++i) f[i] = spreads[i] > 0 ? rng.uniform(1 - spreads[i], 1 + spreads[i]) : 1.0f;
  return f;
}

void apply_model_factors(const QuadrotorModel& nominal, const ModelFactors& f, QuadrotorModel& out) {
  out.mass = nominal.mass * f[0];
  const Eigen::Vector3d s(std::sqrt(double(f[1])), std::sqrt(double(f[2])), std::sqrt(double(f[3])));
  out.inertia = s.asDiagonal() * nominal.inertia * s.asDiagonal();
  out.gravity = nominal.gravity;
  for (int k = 0; k < 3; ++k) out.thrust_curve[k] = nominal.thrust_curve[k] * f[4];
  out.torque_constant = nominal.torque_constant * f[5];
  out.motor_time_constant = nominal.motor_time_constant * f[6];
  for (int r = 0; r < kRotors; ++r) {
    out.rotors[r] = nominal.rotors[r];
    out.rotors[r].position = nominal.rotors[r].position * double(f[7]);
  }
  out.rpm_min = nominal.rpm_min;
  out.rpm_max = nominal.rpm_max;
  out.dt = nominal.dt;
}

void write_model_factors(const ModelFactors& spreads, const ModelFactors& factors, float* out) {
  for (int i = 0; i < kRandomisedFactors; ++i) out[i] = spreads[i] > 0 ? (factors[i] - 1) / spreads[i] : 0.0f;
}

QuadrotorModel perturbed_model(const QuadrotorModel& nominal, float spread, Rng& rng) {
  ModelFactors spreads;
  spreads.fill(spread);
  QuadrotorModel out = nominal;
  apply_model_factors(nominal, draw_model_factors(spreads, rng), out);
  return out;
}

}  // namespace rotorlab
