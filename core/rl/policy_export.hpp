#pragma once
// The trained actor as a firmware-ready C header (the contract of policy_header.hpp):
// weights, the evaluation function, and a test pair from the trainer's current
// observation and its own forward pass.
#include <string>

#include "core/nn/policy_header.hpp"
#include "core/rl/trainer.hpp"

namespace rotorlab {

PolicyHeaderInfo policy_header_info(const Trainer& trainer);
// Another policy of the same run (e.g. the best one a run that never flew kept), trained `steps` steps.
PolicyHeaderInfo policy_header_info(const Trainer& trainer, const nn::Mlp<float>& actor, int64_t steps);
std::string export_policy_header(const Trainer& trainer);
// The network a header holds (read_policy_header), as the trainer's actor: the inverse of
// policy_header_info's layers, for flying the file the drone will run.
nn::Mlp<float> actor_from_header(const PolicyHeaderInfo& info);

}  // namespace rotorlab
