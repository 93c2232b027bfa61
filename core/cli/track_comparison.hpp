#pragma once
// The paper's controller comparison (its trajectory-tracking table, reference §5) in
// simulation: every classical baseline and every given trained policy flies the figure
// eight at each period; the policy rows are the mean, median and minimum over the runs
// and the best run's own errors (the one policy the paper's table reports).
#include <optional>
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

// The period runs are chosen at: the middle one of the list (the paper's normal speed,
// 5.5 s, for its 15 / 5.5 / 3.5 s).
double selection_period(const Comparison& comparison);

// The policy the paper would fly: among the runs that kept control in every flight at
// every period (all runs if none did), the one with the lowest RMSE (with z) at the
// selection period (the paper chose its tracking policy by tracking error among its
// seeds, and its table's figures are that one policy's, flown at every speed). The
// pilot's index, or none without policies.
std::optional<size_t> best_run(const Comparison& comparison);

// The table in Markdown, one row per classical controller and, for the policies, the
// mean, median and minimum over runs per period and, with more than one run, the best
// run's row; RMSE with and without z per period, crashes as infinity; with the paper's
// real-flight numbers after it when the periods are the paper's.
std::string comparison_markdown(const Comparison& comparison);

// Mean, median and minimum of per-run errors (infinite entries are crashed runs).
struct RunStatistics {
  double mean, median, minimum;
};
RunStatistics run_statistics(std::vector<double> errors);

}  // namespace rotorlab::cli
