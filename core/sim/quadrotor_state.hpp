#pragma once
// The integrated state of a quadrotor (17 values, reference §1) and the per-episode
// disturbance. One flat array of a scalar type: the same code runs in float for
// simulation, in double for accuracy tests and on packs of 16 environments in the
// batch; flat storage lets the integrator's whole-state updates vectorise.
#include <array>
#include <initializer_list>

namespace rotorlab {

template <typename T>
struct QuadrotorState {
  static constexpr int kSize = 17;
  // p (3, world, m), q (4, w x y z, body to world), v (3, world, m/s),
  // w (3, body, rad/s), rotor speeds (4, RPM).
  std::array<T, kSize> values;

  T* position() { return &values[0]; }
  T* orientation() { return &values[3]; }
  T* linear_velocity() { return &values[7]; }
  T* angular_velocity() { return &values[10]; }
  T* rpm() { return &values[13]; }
  const T* position() const { return &values[0]; }
  const T* orientation() const { return &values[3]; }
  const T* linear_velocity() const { return &values[7]; }
  const T* angular_velocity() const { return &values[10]; }
  const T* rpm() const { return &values[13]; }
  // Sets n consecutive values starting at `field` (e.g. s.set(s.orientation(), {1, 0, 0, 0})).
  void set(T* field, std::initializer_list<T> v) {
    for (T x : v) *field++ = x;
  }
  T& operator[](int i) { return values[i]; }
  const T& operator[](int i) const { return values[i]; }
};

template <typename T>
struct Disturbance {
  std::array<T, 3> force;   // world, N
  std::array<T, 3> torque;  // body, N m
};

}  // namespace rotorlab
