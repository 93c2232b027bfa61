#pragma once
// The MDP's values that depend on the airframe, resolved once where an environment meets
// its model: the action baseline "hover" becomes that model's hover action.
#include "core/mdp/mdp_config.hpp"
#include "core/sim/quadrotor_model.hpp"

namespace rotorlab {

// `config` with action_baseline fixed to a value (hover_action(model) for "hover"): the
// form reward() takes.
inline MdpConfig resolved_for_model(const MdpConfig& config, const QuadrotorModel& model) {
  MdpConfig c = config;
  if (c.reward.action_baseline.hover) c.reward.action_baseline = {false, static_cast<float>(hover_action(model))};
  return c;
}

}  // namespace rotorlab
