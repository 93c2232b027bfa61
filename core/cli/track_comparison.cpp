#include "core/cli/track_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/control/trajectory.hpp"

namespace rotorlab::cli {
namespace {

const std::vector<double> kPaperPeriods = {15.0, 5.5, 3.5};

// The paper's table (real flights, RMSE with z and in the xy-plane, m; inf: crashed).
struct PaperRow {
  const char* name;
  double values[6];
};
const PaperRow kPaperRows[] = {
    {"PID", {0.23, 0.22, 0.72, 0.72, 0.88, 0.87}},
    {"Geometric", {0.06, 0.04, 0.16, 0.16, 0.36, 0.36}},
    {"Nonlinear", {0.29, 0.11, 0.38, 0.32, INFINITY, INFINITY}},
    {"INDI", {0.21, 0.21, 1.13, 1.13, 1.04, 1.04}},
    {"Ours (policy)", {0.08, 0.08, 0.17, 0.15, 0.24, 0.22}},
};

std::string cell(double x, int digits = 3) {
  if (!std::isfinite(x)) return "∞";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

std::string period_name(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "%g s", t);
  return b;
}

std::string display_name(const std::string& name) {
  if (name == "pid") return "PID";
  if (name == "indi") return "INDI";
  std::string s = name;
  s[0] = static_cast<char>(std::toupper(s[0]));
  return s;
}

void header(std::ostringstream& out, const std::vector<double>& periods) {
  out << "| Controller |";
  for (double t : periods) out << " " << period_name(t) << " e | " << period_name(t) << " e_xy |";
  out << "\n|---|";
  for (size_t i = 0; i < periods.size(); ++i) out << "---|---|";
  out << "\n";
}

}  // namespace

RunStatistics run_statistics(std::vector<double> e) {
  std::sort(e.begin(), e.end());  // infinities last
  RunStatistics s{0, 0, e.front()};
  for (double x : e) s.mean += x / static_cast<double>(e.size());
  const size_t n = e.size();
  s.median = n % 2 ? e[n / 2] : (e[n / 2 - 1] + e[n / 2]) / 2;
  return s;
}

double selection_period(const Comparison& c) { return c.periods[c.periods.size() / 2]; }

std::optional<size_t> best_run(const Comparison& c) {
  const size_t k = c.periods.size() / 2;
  const auto kept_control = [&](size_t i) {
    for (const FlightSummary& f : c.results[i])
      if (f.crashes) return false;
    return true;
  };
  const auto lowest = [&](bool only_kept_control) {
    std::optional<size_t> best;
    for (size_t i = 0; i < c.pilots.size(); ++i)
      if (c.pilots[i].actor && (!only_kept_control || kept_control(i)) &&
          (!best || c.results[i][k].rmse_m < c.results[*best][k].rmse_m))
        best = i;
    return best;
  };
  const std::optional<size_t> best = lowest(true);
  return best ? best : lowest(false);
}

Comparison run_comparison(std::vector<Pilot> pilots, const std::vector<double>& periods, int cycles, int seeds,
                          const ClipOptions& clip, const TrackingConditions& conditions) {
  Comparison c;
  c.periods = periods;
  c.cycles = cycles;
  c.seeds = seeds;
  c.pilots = std::move(pilots);
  for (const Pilot& p : c.pilots) {
    c.results.emplace_back();
    for (double t : periods) c.results.back().push_back(fly(p, LissajousTrajectory(t, cycles), clip, conditions, seeds));
  }
  return c;
}

std::string comparison_markdown(const Comparison& c) {
  std::ostringstream out;
  int policies = 0;
  for (const Pilot& p : c.pilots) policies += p.actor != nullptr;
  out << "Figure eight, " << c.cycles << " cycle" << (c.cycles > 1 ? "s" : "") << ", " << c.seeds << " seed"
      << (c.seeds > 1 ? "s" : "") << " per controller (simulation; e: RMSE with z, e_xy: without z, m; ∞: crashed)\n\n";
  header(out, c.periods);
  std::string notes;  // crashes, and which run is the best
  // One pilot's row: its flights' errors per period.
  const auto pilot_row = [&](const std::string& label, size_t i) {
    out << "| " << label << " |";
    for (size_t k = 0; k < c.periods.size(); ++k) {
      const FlightSummary& f = c.results[i][k];
      out << " " << cell(f.rmse_m) << " | " << cell(f.rmse_xy_m) << " |";
      if (f.crashes)
        notes += label + " at " + period_name(c.periods[k]) + ": " + std::to_string(f.crashes) + "/" +
                 std::to_string(f.flights.size()) + " flights crashed\n";
    }
    out << "\n";
  };
  for (size_t i = 0; i < c.pilots.size(); ++i)
    if (!c.pilots[i].actor) pilot_row(display_name(c.pilots[i].name), i);
  if (policies > 0) {
    std::vector<RunStatistics> with_z, without_z;
    for (size_t k = 0; k < c.periods.size(); ++k) {
      std::vector<double> e, exy;
      int crashed_runs = 0;
      for (size_t i = 0; i < c.pilots.size(); ++i)
        if (c.pilots[i].actor) {
          e.push_back(c.results[i][k].rmse_m);
          exy.push_back(c.results[i][k].rmse_xy_m);
          crashed_runs += c.results[i][k].crashes > 0;
        }
      with_z.push_back(run_statistics(e));
      without_z.push_back(run_statistics(exy));
      if (crashed_runs)
        notes += "Ours at " + period_name(c.periods[k]) + ": " + std::to_string(crashed_runs) + "/" +
                 std::to_string(policies) + " runs crashed\n";
    }
    const char* labels[] = {"mean", "median", "minimum"};
    for (int row = 0; row < 3; ++row) {
      out << "| Ours, " << labels[row] << " of " << policies << " run" << (policies > 1 ? "s" : "") << " |";
      for (size_t k = 0; k < c.periods.size(); ++k) {
        const RunStatistics &a = with_z[k], &b = without_z[k];
        const double x = row == 0 ? a.mean : row == 1 ? a.median : a.minimum;
        const double y = row == 0 ? b.mean : row == 1 ? b.median : b.minimum;
        out << " " << cell(x) << " | " << cell(y) << " |";
      }
      out << "\n";
    }
    if (policies > 1) {
      const size_t best = *best_run(c);
      const std::string label = "Ours, best run at " + period_name(selection_period(c));
      pilot_row(label, best);
      notes += label + ": " + c.pilots[best].source + "\n";
    }
  }
  if (!notes.empty()) out << "\n" << notes;
  if (c.periods == kPaperPeriods) {
    out << "\nThe paper's real-flight numbers (its controller-comparison table, reference §5):\n\n";
    header(out, c.periods);
    for (const PaperRow& r : kPaperRows) {
      out << "| " << r.name << " |";
      for (double v : r.values) out << " " << cell(v, 2) << " |";
      out << "\n";
    }
  }
  return out.str();
}

}  // namespace rotorlab::cli
