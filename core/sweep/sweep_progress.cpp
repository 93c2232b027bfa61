#include "core/sweep/sweep_progress.hpp"

#include <unistd.h>

#include <cstdio>

#include "core/plot/svg_figure.hpp"

namespace rotorlab {

std::string format_duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600) std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, s % 3600 / 60);
  else if (s >= 60) std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buffer, sizeof buffer, "%lds", s);
  return buffer;
}

SweepProgress::SweepProgress() : terminal_(::isatty(STDOUT_FILENO)), start_(Clock::now()), last_print_(start_) {}

void SweepProgress::show(const SweepCounts& c) {
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (start_steps_ < 0) start_steps_ = c.steps_done;
  char counts[160];
  std::snprintf(counts, sizeof counts, "%zu/%zu runs done, %zu running, %zu pending, %zu failed",
                c.done, c.done + c.running + c.pending + c.failed, c.running, c.pending, c.failed);
  const double rate = (c.steps_done - start_steps_) / std::max(elapsed, 1e-9);
  const std::string eta = rate > 0 && c.steps_done < c.steps_total
                              ? format_duration((c.steps_total - c.steps_done) / rate)
                              : "-";
  char line[320];
  std::snprintf(line, sizeof line, "%s; %s of %s steps; elapsed %s, ETA %s", counts,
                plot::compact_number(static_cast<double>(c.steps_done)).c_str(),
                plot::compact_number(static_cast<double>(c.steps_total)).c_str(), format_duration(elapsed).c_str(),
                eta.c_str());
  if (terminal_) {
    std::printf("\r%-130s", line);
    drawn_ = true;
  } else if (counts != last_counts_ || now - last_print_ > std::chrono::minutes(1)) {
    std::printf("%s\n", line);
    last_print_ = now;
  }
  last_counts_ = counts;
  std::fflush(stdout);
}

void SweepProgress::finish() {
  if (drawn_) std::printf("\n");
  drawn_ = false;
  std::fflush(stdout);
}

}  // namespace rotorlab
