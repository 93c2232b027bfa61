#pragma once
// metrics.csv, a run folder's learning curve: one row per evaluation, appended as the run
// goes, with the flight check's numbers where one ran. Columns are found by their header
// names, so files from before a column was added still read.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "core/rl/evaluation.hpp"
#include "core/rl/flight_check.hpp"
#include "core/mdp/mdp_config.hpp"

namespace rotorlab {

extern const char* const kMetricsHeader;

// Appends rows; each is flushed at once, and sync() puts them on disk before a checkpoint
// records the file's fingerprint.
class MetricsWriter {
 public:
  explicit MetricsWriter(const std::filesystem::path& path);
  void append(int64_t step, double wall_seconds, const EvaluationResult& curve, const RewardWeights& weights,
              const std::optional<FlightCheckResult>& check);
  void sync();

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

struct MetricsRow {
  int64_t step = 0;
  double wall_seconds = 0, length_mean = 0, length_std = 0, return_mean = 0, return_std = 0;
};
// Throws std::runtime_error naming the file, line and column for a row that no run writes:
// a value that is not a number or impossible (a negative length or spread), a step that
// does not follow the one before (a duplicate row), a row of the wrong width. A last line
// without its newline is a row cut short by a crash and is left out.
std::vector<MetricsRow> read_metrics(const std::filesystem::path& path);
// The step of the last evaluation, 0 when there is none yet (cheap: reads the tail).
int64_t last_metrics_step(const std::filesystem::path& path);
// Cuts the file back to its first `bytes` (the rows a checkpoint had seen: later ones came
// from training the resumed run does again) and returns the wall-clock seconds of the
// last row kept, 0 when none.
double truncate_metrics(const std::filesystem::path& path, uint64_t bytes);

}  // namespace rotorlab
