#pragma once
// Integral action around the policy (rotorlab's recipe; the paper has none). A policy
// that sees only the position error p settles where its own output balances the
// disturbance and its learned bias: a few centimetres to decimetres off, the offset of a
// proportional controller. Shown instead p + k_i z, with z the integral of p, the loop
// can rest only where p = 0 (z keeps moving otherwise), whatever the policy's bias or a
// constant disturbance; it is the setpoint shift of a classical PI loop, slow against
// the policy's own response. |k_i z| is bounded per axis (anti-windup), so a crash or a
// far target cannot wind it up without limit.
//
// The same arithmetic runs everywhere the policy flies: the training environments (error
// = p, the setpoint is the origin), the policy controller (error = p - reference, before
// the clip) and the firmware, once per control step and at the episode's first
// observation, in this order: integrate the new error, then shift the observation.
#include "core/mdp/mdp_config.hpp"
#include "core/sim/simd_pack.hpp"

namespace rotorlab {

// The integral action of one control loop: k_i dt and the bound on the shift.
struct PositionIntegral {
  float gain_dt = 0;  // 0: no integral action
  float limit = 0;
  bool on() const { return gain_dt != 0; }
};

inline PositionIntegral position_integral(const MdpConfig& c, double dt) {
  return {c.position_integral_gain * static_cast<float>(dt), c.position_integral_limit};
}

// Advances the shift s = k_i z by one control step: s += k_i dt e, clamped to the limit.
// T is float or a SIMD pack.
template <typename T>
inline void advance_position_integral(const PositionIntegral& integral, const T error[3], T shift[3]) {
  const T gain_dt = T(integral.gain_dt), limit = T(integral.limit);
  for (int i = 0; i < 3; ++i) shift[i] = clamp_to(shift[i] + gain_dt * error[i], -limit, limit);
}

}  // namespace rotorlab
