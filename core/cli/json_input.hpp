#pragma once
// JSON files named on the command line (--eval-overrides FILE): read whole, and a
// missing or malformed file is a CommandError naming it.
#include <nlohmann/json.hpp>
#include <string>

namespace rotorlab::cli {

nlohmann::json read_json_file(const std::string& path);

}  // namespace rotorlab::cli
