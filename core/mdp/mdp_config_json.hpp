#pragma once
// MdpConfig as strict JSON and its checks, beside the struct: one field list (in the form
// of core/util/json_fields.hpp) writes, reads and names the fields; the checks hold the
// values to what an MDP can be, naming the field (FieldError).
#include <nlohmann/json.hpp>
#include <string>

#include "core/mdp/mdp_config.hpp"

namespace rotorlab {

nlohmann::json mdp_config_to_json(const MdpConfig& config);
// Overrides the fields `in` names; `where` is its dotted path ("mdp") for the errors.
void mdp_config_from_json(const nlohmann::json& in, const std::string& where, MdpConfig& config);
void validate_mdp_config(const MdpConfig& config, const std::string& where = "mdp");

}  // namespace rotorlab
