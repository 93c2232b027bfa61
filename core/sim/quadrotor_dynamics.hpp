#pragma once
// Rigid-body quadrotor dynamics with first-order rotor lag, integrated by classic RK4
// (reference §1). Written as straight-line scalar code over a scalar type T so that one
// implementation serves single environments, double-precision tests and the batch,
// where loops over environments around rk4_step vectorise.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "core/sim/quadrotor_model.hpp"
#include "core/sim/quadrotor_state.hpp"
#include "core/sim/simd_pack.hpp"

namespace rotorlab {

// The model's constants in the form the integrator consumes: per-rotor thrust
// direction and moment arm (r x d + Kd t) so that force and torque are two sums.
template <typename T>
struct DynamicsConstants {
  T inverse_mass;
  T inertia[3][3];
  T inverse_inertia[3][3];
  T gravity[3];
  T thrust_direction[kRotors][3];
  T moment[kRotors][3];
  T k0, k1, k2;
  T rpm_min, rpm_max, inverse_time_constant;
  T dt;
  bool rotor_delay;  // false: rotors reach their setpoint instantly (ablation)
  // Shortcuts for the common airframe (the Crazyflie's): they skip multiplications by
  // zeros, which is a third of the step's arithmetic; the general path stays exact.
  bool thrust_along_body_z;
  bool diagonal_inertia;

  DynamicsConstants(const QuadrotorModel& m, bool with_rotor_delay = true) {
    inverse_mass = T(1 / m.mass);
    const Eigen::Matrix3d inv = m.inertia.inverse();
    for (int i = 0; i < 3; ++i) {
      gravity[i] = T(m.gravity[i]);
      for (int j = 0; j < 3; ++j) {
        inertia[i][j] = T(m.inertia(i, j));
        inverse_inertia[i][j] = T(inv(i, j));
      }
    }
    for (int r = 0; r < kRotors; ++r) {
      const auto& g = m.rotors[r];
      const Eigen::Vector3d arm = g.position.cross(g.thrust_direction) + m.torque_constant * g.torque_direction;
      for (int i = 0; i < 3; ++i) {
        thrust_direction[r][i] = T(g.thrust_direction[i]);
        moment[r][i] = T(arm[i]);
      }
    }
    k0 = T(m.thrust_curve[0]);
    k1 = T(m.thrust_curve[1]);
    k2 = T(m.thrust_curve[2]);
    rpm_min = T(m.rpm_min);
    rpm_max = T(m.rpm_max);
    inverse_time_constant = T(1 / m.motor_time_constant);
    dt = T(m.dt);
    rotor_delay = with_rotor_delay;
    thrust_along_body_z = true;
    for (const auto& g : m.rotors) thrust_along_body_z &= g.thrust_direction == Eigen::Vector3d(0, 0, 1);
    diagonal_inertia = m.inertia.isDiagonal(0.0);
  }
};

// Time derivative of the state for rotor setpoints `sp` (RPM), reference §1. T is the
// state's scalar (float, double or Pack), S the constants' (float or double).
#define ROTORLAB_INLINE inline __attribute__((always_inline))

// The airframe switches are template parameters so each of the four stages is straight-line
// code (rk4_step picks the variant once per step).
template <bool kRotorDelay, bool kBodyZ, bool kDiagonal, typename T, typename S>
ROTORLAB_INLINE QuadrotorState<T> state_derivative(const DynamicsConstants<S>& c, const QuadrotorState<T>& s,
                                                   const T sp[kRotors], const Disturbance<T>& d) {
  QuadrotorState<T> ds;
  T f[kRotors];
  for (int r = 0; r < kRotors; ++r) {
    const T w = s.rpm()[r];
    f[r] = c.k0 + (c.k1 + c.k2 * w) * w;
    ds.rpm()[r] = kRotorDelay ? (sp[r] - w) * T(c.inverse_time_constant) : T(0);
  }
  T torque[3];
  for (int i = 0; i < 3; ++i) torque[i] = f[0] * c.moment[0][i] + f[1] * c.moment[1][i] + f[2] * c.moment[2][i] + f[3] * c.moment[3][i];

  const T qw = s.orientation()[0], qx = s.orientation()[1], qy = s.orientation()[2], qz = s.orientation()[3];
  // Body thrust rotated into the world frame: R(q) F.
  T thrust_world[3];
  if constexpr (kBodyZ) {
    const T fz = f[0] + f[1] + f[2] + f[3];
    thrust_world[0] = 2 * (qx * qz + qw * qy) * fz;
    thrust_world[1] = 2 * (qy * qz - qw * qx) * fz;
    thrust_world[2] = (1 - 2 * (qx * qx + qy * qy)) * fz;
  } else {
    T force[3];
    for (int i = 0; i < 3; ++i)
      force[i] = f[0] * c.thrust_direction[0][i] + f[1] * c.thrust_direction[1][i] +
                 f[2] * c.thrust_direction[2][i] + f[3] * c.thrust_direction[3][i];
    const T R[3][3] = {{1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)},
                       {2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)},
                       {2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)}};
    for (int i = 0; i < 3; ++i) thrust_world[i] = R[i][0] * force[0] + R[i][1] * force[1] + R[i][2] * force[2];
  }
  for (int i = 0; i < 3; ++i) {
    ds.position()[i] = s.linear_velocity()[i];
    ds.linear_velocity()[i] = (thrust_world[i] + d.force[i]) * c.inverse_mass + c.gravity[i];
  }
  // q' = 1/2 q (x) (0, w)
  const T wx = s.angular_velocity()[0], wy = s.angular_velocity()[1], wz = s.angular_velocity()[2];
  ds.orientation()[0] = T(-0.5) * (qx * wx + qy * wy + qz * wz);
  ds.orientation()[1] = T(0.5) * (qw * wx + qy * wz - qz * wy);
  ds.orientation()[2] = T(0.5) * (qw * wy - qx * wz + qz * wx);
  ds.orientation()[3] = T(0.5) * (qw * wz + qx * wy - qy * wx);
  // w' = J^-1 (tau + t_r - w x (J w))
  const T* w = s.angular_velocity();
  T Jw[3], net[3];
  if constexpr (kDiagonal) {
    for (int i = 0; i < 3; ++i) Jw[i] = c.inertia[i][i] * w[i];
  } else {
    for (int i = 0; i < 3; ++i) Jw[i] = c.inertia[i][0] * w[0] + c.inertia[i][1] * w[1] + c.inertia[i][2] * w[2];
  }
  net[0] = torque[0] + d.torque[0] - (w[1] * Jw[2] - w[2] * Jw[1]);
  net[1] = torque[1] + d.torque[1] - (w[2] * Jw[0] - w[0] * Jw[2]);
  net[2] = torque[2] + d.torque[2] - (w[0] * Jw[1] - w[1] * Jw[0]);
  if constexpr (kDiagonal) {
    for (int i = 0; i < 3; ++i) ds.angular_velocity()[i] = c.inverse_inertia[i][i] * net[i];
  } else {
    for (int i = 0; i < 3; ++i)
      ds.angular_velocity()[i] =
          c.inverse_inertia[i][0] * net[0] + c.inverse_inertia[i][1] * net[1] + c.inverse_inertia[i][2] * net[2];
  }
  return ds;
}

template <typename T, typename S>
ROTORLAB_INLINE QuadrotorState<T> add_scaled(const QuadrotorState<T>& s, S h, const QuadrotorState<T>& ds) {
  QuadrotorState<T> out;
  const T step = h;
  for (int i = 0; i < QuadrotorState<T>::kSize; ++i) out[i] = s[i] + step * ds[i];
  return out;
}

template <bool kRotorDelay, bool kBodyZ, bool kDiagonal, typename T, typename S>
ROTORLAB_INLINE void rk4_stages(const DynamicsConstants<S>& c, QuadrotorState<T>& s, const T sp[kRotors],
                                const Disturbance<T>& d) {
  const S h = c.dt;
  const auto derivative = [&](const QuadrotorState<T>& x) {
    return state_derivative<kRotorDelay, kBodyZ, kDiagonal>(c, x, sp, d);
  };
  const QuadrotorState<T> k1 = derivative(s);
  const QuadrotorState<T> k2 = derivative(add_scaled(s, h / 2, k1));
  const QuadrotorState<T> k3 = derivative(add_scaled(s, h / 2, k2));
  const QuadrotorState<T> k4 = derivative(add_scaled(s, h, k3));
  const T h6 = h / 6;
  for (int i = 0; i < QuadrotorState<T>::kSize; ++i) s[i] += h6 * (k1[i] + 2 * (k2[i] + k3[i]) + k4[i]);
}

// One control step: actions in [-1, 1] (clamped here) become RPM setpoints held over
// the four RK4 stages; afterwards the quaternion is renormalised and the rotor speeds
// clamped to their range. `speed`: the fraction of its setpoint a command gets (below 1
// when the battery sags, MdpConfig::thrust_sag).
template <typename T, typename S>
inline void rk4_step(const DynamicsConstants<S>& c, QuadrotorState<T>& s, const T action[kRotors],
                     const Disturbance<T>& d, T speed) {
  T sp[kRotors];
  for (int r = 0; r < kRotors; ++r) {
    const T a = clamp_to(action[r], T(-1), T(1));
    sp[r] = (c.rpm_min + (a + T(1)) * T(0.5) * T(c.rpm_max - c.rpm_min)) * speed;
    if (!c.rotor_delay) s.rpm()[r] = sp[r];
  }
  if (c.thrust_along_body_z && c.diagonal_inertia) {  // the Crazyflie
    if (c.rotor_delay)
      rk4_stages<true, true, true>(c, s, sp, d);
    else
      rk4_stages<false, true, true>(c, s, sp, d);
  } else {
    if (c.rotor_delay)
      rk4_stages<true, false, false>(c, s, sp, d);
    else
      rk4_stages<false, false, false>(c, s, sp, d);
  }
  for (int i = 0; i < kRotors; ++i) s.rpm()[i] = clamp_to(s.rpm()[i], T(c.rpm_min), T(c.rpm_max));
  using std::sqrt;
  const T* q = s.orientation();
  const T inv_norm = T(1) / sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) s.orientation()[i] *= inv_norm;
}

template <typename T, typename S>
inline void rk4_step(const DynamicsConstants<S>& c, QuadrotorState<T>& s, const T action[kRotors],
                     const Disturbance<T>& d) {
  rk4_step(c, s, action, d, T(1));
}

// The single environment's step is compiled once, in quadrotor_dynamics.cpp, with the
// flags that suit scalar code (see core/CMakeLists.txt); without this every file that
// steps a float state would carry its own copy and the linker could pick any of them.
extern template void rk4_step<float, float>(const DynamicsConstants<float>&, QuadrotorState<float>&,
                                            const float*, const Disturbance<float>&, float);

}  // namespace rotorlab
