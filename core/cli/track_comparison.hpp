#pragma once
// The paper's controller comparison (its trajectory-tracking table, reference §5) in
// simulation: every classical baseline and every given trained policy flies the figure
// eight at each period; the policy row is the mean, median and minimum over the runs.
#include <string>
#include <vector>

#include "core/cli/track_pilots.hpp"

namespace rotorlab::cli {

struct Comparison {
  std::vector<double> periods;  // s
  int cycles = 4, seeds = 1;
  std::vector<Pilot> pilots;                        // classical first, then the policies
  std::vector<std::vector<FlightSummary>> results;  // [pilot][period]
};

Comparison run_comparison(std::vector<Pilot> pilots, const std::vector<double>& periods, int cycles, int seeds,
                          const ClipOptions& clip, const TrackingConditions& conditions);

// The table in Markdown, one row per classical controller and three for the policies
// (mean, median, minimum over runs), RMSE with and without z per period, crashes as
// infinity; with the paper's real-flight numbers after it when the periods are the
// paper's.
std::string comparison_markdown(const Comparison& comparison);

// Mean, median and minimum of per-run errors (infinite entries are crashed runs).
struct RunStatistics {
  double mean, median, minimum;
};
RunStatistics run_statistics(std::vector<double> errors);

}  // namespace rotorlab::cli
