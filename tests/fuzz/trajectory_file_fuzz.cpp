// Fuzz target: the waypoint file (`track --trajectory waypoints:FILE` / steps:FILE), and
// the trajectories built from what it accepts, sampled over their duration.
#include <cmath>
#include <cstdlib>

#include "core/control/trajectory.hpp"
#include "core/control/waypoint_file.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

void sample(const rotorlab::Trajectory& t) {
  const double d = t.duration();
  for (int k = 0; k <= 8; ++k) {
    const rotorlab::TrajectoryPoint p = t.at(d * k / 8);
    if (!p.position.allFinite()) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<rotorlab::Waypoint> points;
  try {
    points = rotorlab::parse_waypoints(fuzz::text(data, size), "fuzz.txt");
  } catch (const rotorlab::TrajectoryError&) {
    return 0;
  }
  try {
    sample(rotorlab::WaypointTrajectory(points));
  } catch (const rotorlab::TrajectoryError&) {
  }
  try {
    sample(rotorlab::StepTrajectory(points, 1.0));
  } catch (const rotorlab::TrajectoryError&) {
  }
  return 0;
}
