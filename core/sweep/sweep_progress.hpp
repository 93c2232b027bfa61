#pragma once
// The overall progress of a sweep on one line: runs done, running, pending and failed,
// training steps, and an ETA from the steps trained since the display started (so a
// resumed sweep does not count what earlier sessions did). Redrawn in place on a
// terminal; otherwise (logs, CI) printed when the counts change and once a minute.
#include <chrono>
#include <cstdint>
#include <string>

#include "core/sweep/run_status.hpp"

namespace rotorlab {

class SweepProgress {
 public:
  SweepProgress();
  void show(const SweepCounts& counts);
  void finish();  // ends a redrawn line

 private:
  using Clock = std::chrono::steady_clock;
  bool terminal_;
  Clock::time_point start_, last_print_;
  int64_t start_steps_ = -1;
  std::string last_counts_;
  bool drawn_ = false;
};

std::string format_duration(double seconds);  // "45s", "12m05s", "3h07m"

}  // namespace rotorlab
