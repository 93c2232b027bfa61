#pragma once
// A user's waypoint list as text: one waypoint per line, "t x y z" (seconds, metres,
// world frame relative to the hover point), separated by spaces or commas; blank lines
// and lines starting with '#' are skipped. Bad lines throw TrajectoryError naming the
// file, line and problem; the times' order is checked by the trajectory itself.
#include <string>
#include <vector>

#include "core/control/trajectory.hpp"

namespace rotorlab {

std::vector<Waypoint> parse_waypoints(const std::string& text, const std::string& source);
std::vector<Waypoint> load_waypoint_file(const std::string& path);

}  // namespace rotorlab
