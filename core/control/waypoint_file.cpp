#include "core/control/waypoint_file.hpp"

#include <fstream>
#include <sstream>
#include <string>

#include "core/util/json_limits.hpp"

namespace rotorlab {

std::vector<Waypoint> parse_waypoints(const std::string& text, const std::string& source) {
  std::vector<Waypoint> out;
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    for (char& c : line)
      if (c == ',') c = ' ';
    std::istringstream fields(line);
    double v[4];
    std::string extra;
    const std::string where = source + " line " + std::to_string(number) + ": ";
    for (double& x : v)
      if (!(fields >> x)) throw TrajectoryError(where + "expected four numbers \"t x y z\", got \"" + line + "\"");
    if (fields >> extra) throw TrajectoryError(where + "expected four numbers \"t x y z\", got extra \"" + extra + "\"");
    out.push_back({v[0], {v[1], v[2], v[3]}});
  }
  return out;
}

std::vector<Waypoint> load_waypoint_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TrajectoryError("cannot open waypoint file " + path);
  const std::string text = read_at_most(in);
  if (text.size() > kMaxJsonBytes)
    throw TrajectoryError("waypoint file " + path + " is longer than " + std::to_string(kMaxJsonBytes >> 20) +
                          " MiB, rotorlab's limit for a text input");
  return parse_waypoints(text, path);
}

}  // namespace rotorlab
