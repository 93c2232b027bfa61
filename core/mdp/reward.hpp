#pragma once
// The paper's reward (reference §2), from the state before the step and the applied
// action: reward = -scale * cost + constant with
//   cost = Cp |p|^2 + Cq (1 - q_w^2) + Cv |v|^2 + Cw |w|^2 + Ca |a - baseline|^2
// plus rotorlab's optional Cp1 |p| (RewardConfig::position_norm_weight; the paper has none).
// q_w^2 is taken as an argument so that the replay buffer can recompute rewards from a
// stored rotation matrix: q_w^2 = (1 + trace R) / 4. `c` is resolved for the model
// (mdp_for_model.hpp): its baseline is a value.
#include <cmath>

#include "core/mdp/mdp_config.hpp"

namespace rotorlab {

template <typename T>
inline T reward(const RewardWeights& w, const MdpConfig& c, const T p[3], T qw_squared, const T v[3],
                const T omega[3], const T action[4]) {
  T pp = 0, vv = 0, ww = 0, aa = 0;
  for (int i = 0; i < 3; ++i) {
    pp += p[i] * p[i];
    vv += v[i] * v[i];
    ww += omega[i] * omega[i];
  }
  // Unresolved ("hover" without a model) is a caller's bug: NaN rewards show it at once
  // instead of a quietly wrong baseline.
  const float baseline = c.reward.action_baseline.hover ? std::nanf("") : c.reward.action_baseline.value;
  for (int i = 0; i < 4; ++i) {
    const T a = action[i] - T(baseline);
    aa += a * a;
  }
  T cost = T(w.position) * pp + T(w.orientation) * (T(1) - qw_squared) + T(w.linear_velocity) * vv +
                 T(w.angular_velocity) * ww + T(w.action) * aa;
  // Behind a branch so that without it the arithmetic (and training) is the paper's, bit for bit.
  if (c.reward.position_norm_weight != 0) {
    using std::sqrt;
    cost += T(c.reward.position_norm_weight) * sqrt(pp);
  }
  return T(c.reward.constant) - T(c.reward.scale) * cost;
}

// The same reward from an observation's first 18 values (p, R row-major, v, w).
inline float reward_from_observation(const RewardWeights& w, const MdpConfig& c, const float* obs,
                                     const float action[4]) {
  const float qw_squared = (1.0f + obs[3] + obs[7] + obs[11]) * 0.25f;
  return reward(w, c, obs, qw_squared, obs + 12, obs + 15, action);
}

}  // namespace rotorlab
