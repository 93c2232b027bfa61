#pragma once
// One rollout of `rotorlab simulate`: a JSON line with the initial state and the actions
// in, a JSON line with the state after each action out. Bad input (and a state that
// leaves float range) throws an exception naming the field or the step.
#include <string>

#include "core/sim/quadrotor_dynamics.hpp"

namespace rotorlab::cli {

std::string simulate_line(const std::string& line, const DynamicsConstants<float>& constants);

}  // namespace rotorlab::cli
