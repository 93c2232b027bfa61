#pragma once
// Observation layout (reference §2). The first 18 values are shared by actor and
// critic: p (3), R(q) row-major (9), v (3), w (3). `stride` lets the same writer fill
// one environment's contiguous vector (stride 1) or one column of a batch stored
// feature-major (stride = batch width), which is how the networks read a batch.
#include <cmath>
#include <cstddef>
#include <cstring>

#include "core/mdp/mdp_config.hpp"
#include "core/sim/quadrotor_state.hpp"
#include "core/sim/simd_pack.hpp"

namespace rotorlab {

constexpr int kStateObservationDim = 18;

template <typename T, typename Out>
inline void write_state_observation(const QuadrotorState<T>& s, Out* out, std::ptrdiff_t stride) {
  const T qw = s.orientation()[0], qx = s.orientation()[1], qy = s.orientation()[2], qz = s.orientation()[3];
  const T values[kStateObservationDim] = {
      s.position()[0], s.position()[1], s.position()[2],
      1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy),
      2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx),
      2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy),
      s.linear_velocity()[0], s.linear_velocity()[1], s.linear_velocity()[2],
      s.angular_velocity()[0], s.angular_velocity()[1], s.angular_velocity()[2]};
  for (int i = 0; i < kStateObservationDim; ++i) put(out + i * stride, values[i]);
}

// How many control steps late the actor sees state value i under an episode's delay:
// position (0..2) and linear velocity (12..14) also take the position-velocity delay.
inline int observation_delay_of(const ObservationDelay& d, int i) {
  const bool position_or_velocity = i < 3 || (i >= 12 && i < 15);
  return position_or_velocity ? d.largest() : d.state;
}

// Standard deviation of the actor's observation noise for each of the 18 state values.
inline float observation_noise_std(const MdpConfig& c, int i) {
  return i < 3 ? c.noise_position : i < 12 ? c.noise_orientation : i < 15 ? c.noise_linear_velocity
                                                                           : c.noise_angular_velocity;
}

// The privileged values, MdpConfig::privileged_observation_dim() of them: the 18 state
// values noise-free, disturbance force and torque, then (with rotor delay) rotor speeds
// normalised to [-1, 1], then (with integral action) the position shift. The replay
// buffer stores them whatever the critic sees, so rewards can be recomputed from the
// true state. With randomisation the environment appends the model's drawn factors
// (model_randomisation.hpp) after these.
constexpr int kPrivilegedObservationMaxDim = kStateObservationDim + 13 + kRandomisedFactors;
template <typename T>
inline void write_privileged_observation(const QuadrotorState<T>& s, const Disturbance<T>& d,
                                         const T integral_shift[3], const MdpConfig& c, T rpm_min, T rpm_max,
                                         T* out) {
  write_state_observation(s, out, 1);
  T* tail = out + kStateObservationDim;
  for (int i = 0; i < 3; ++i) {
    tail[i] = d.force[i];
    tail[3 + i] = d.torque[i];
  }
  tail += 6;
  if (c.rotor_delay) {
    for (int i = 0; i < 4; ++i) tail[i] = (s.rpm()[i] - rpm_min) / (rpm_max - rpm_min) * 2 - 1;
    tail += 4;
  }
  if (c.position_integral())
    for (int i = 0; i < 3; ++i) tail[i] = integral_shift[i];
}

// What the critic sees, MdpConfig::critic_observation_dim() values, decided here only:
// the privileged values with the asymmetric critic, else the actor's observation, which
// `actor_observation(out)` writes (called only then: the replay buffer rebuilds it).
template <class ActorObservation>
inline void write_critic_observation(const MdpConfig& c, const float* privileged,
                                     ActorObservation&& actor_observation, float* out) {
  if (c.asymmetric_critic)
    std::memcpy(out, privileged, static_cast<size_t>(c.critic_observation_dim()) * sizeof(float));
  else
    actor_observation(out);
}

// The termination test of reference §2: out of the position box, or a velocity limit,
// or a non-finite state (treated as a crash rather than propagated).
template <typename T>
inline bool is_terminal(const QuadrotorState<T>& s, const MdpConfig& c) {
  bool out = false;
  for (int i = 0; i < 3; ++i) {
    out |= !(std::abs(s.position()[i]) <= T(c.position_limit));
    out |= !(std::abs(s.linear_velocity()[i]) <= T(c.linear_velocity_limit));
    out |= !(std::abs(s.angular_velocity()[i]) <= T(c.angular_velocity_limit));
  }
  return out;
}

}  // namespace rotorlab
