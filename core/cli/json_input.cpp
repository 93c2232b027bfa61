#include "core/cli/json_input.hpp"

#include <fstream>

#include "core/cli/commands.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab::cli {

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CommandError("cannot open " + path);
  try {
    return parse_json(in);
  } catch (const nlohmann::json::exception& e) {
    throw CommandError(path + " is not valid JSON: " + e.what());
  }
}

}  // namespace rotorlab::cli
