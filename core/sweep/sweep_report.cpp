#include "core/sweep/sweep_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/sweep/run_files.hpp"

namespace rotorlab {

namespace fs = std::filesystem;

namespace {

double mean_of(const std::vector<double>& v) {
  double sum = 0;
  for (const double x : v) sum += x;
  return v.empty() ? NAN : sum / static_cast<double>(v.size());
}

// Sample standard deviation (n - 1); 0 for a single seed.
double std_of(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = mean_of(v);
  double sum = 0;
  for (const double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

struct SeedRun {
  std::vector<MetricsRow> metrics;
  RunResult result;
};

ConfigurationSummary summarise(const SweepConfiguration& c, const std::vector<SeedRun>& runs,
                               const std::vector<int64_t>& checkpoints) {
  ConfigurationSummary s;
  s.label = c.label;
  s.seeds_complete = runs.size();
  // Per step, the seeds' evaluations.
  std::map<int64_t, std::vector<const MetricsRow*>> by_step;
  for (const auto& r : runs)
    for (const auto& row : r.metrics) by_step[row.step].push_back(&row);
  for (const auto& [step, rows] : by_step) {
    if (rows.size() != runs.size()) continue;  // a step not every seed evaluated
    std::vector<double> length, ret;
    for (const auto* row : rows) length.push_back(row->length_mean), ret.push_back(row->return_mean);
    s.curve.push_back({step, mean_of(length), std_of(length), mean_of(ret), std_of(ret)});
  }
  for (const int64_t checkpoint : checkpoints) {
    const auto it = std::find_if(s.curve.begin(), s.curve.end(), [&](const CurvePoint& p) { return p.step == checkpoint; });
    s.length_at.push_back(it == s.curve.end() ? NAN : it->length_mean);
    s.return_at.push_back(it == s.curve.end() ? NAN : it->return_mean);
  }
  std::vector<double> survival, error, error_xy;
  for (const auto& r : runs) {
    survival.push_back(r.result.hover_survival);
    error.push_back(r.result.hover_position_error_m);
    error_xy.push_back(r.result.hover_position_error_xy_m);
  }
  s.hover_survival = seed_statistics(survival);
  s.hover_error_m = seed_statistics(error);
  s.hover_error_xy_m = seed_statistics(error_xy);
  return s;
}

// A label as a Markdown table cell: a '|' would end the cell, a line break the row.
std::string table_cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}

std::string format(const char* pattern, double v) {
  if (!std::isfinite(v)) return "–";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, pattern, v);
  return buffer;
}

}  // namespace

SeedStatistics seed_statistics(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  SeedStatistics s;
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  s.mean = mean_of(values);
  s.median = n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
  s.min = values.front();
  return s;
}

SweepReport build_report(const fs::path& sweep_dir, const SweepDefinition& sweep) {
  SweepReport report;
  report.checkpoints = sweep.checkpoints;
  report.seeds = sweep.seeds.size();
  // The length an evaluation flies (the paper's), whatever the runs trained with.
  report.episode_steps = under_paper_conditions(sweep.configurations.front().config.mdp).episode_steps;
  if (!sweep.evaluation_overrides.empty()) report.evaluated_under = sweep.evaluation_overrides.dump();
  for (size_t c = 0; c < sweep.configurations.size(); ++c) {
    std::vector<SeedRun> runs;
    for (size_t s = 0; s < sweep.seeds.size(); ++s) {
      const size_t run = c * sweep.seeds.size() + s;
      const RunFiles f = run_files(sweep_dir, sweep, run);
      std::string problem;
      const auto result = read_result(f.result, &problem);
      if (!problem.empty()) throw SweepError("cannot report: " + problem);
      if (!result || result->steps != sweep.steps) continue;
      std::vector<MetricsRow> metrics;
      try {
        metrics = read_metrics(f.metrics);
      } catch (const std::runtime_error& e) {
        throw SweepError(std::string("cannot report: ") + e.what());
      }
      if (metrics.empty() || metrics.back().step != sweep.steps)
        throw SweepError("cannot report: " + f.metrics.string() +
                         (metrics.empty() ? " holds no evaluation" : " ends at step " + std::to_string(metrics.back().step)) +
                         ", though " + f.result.string() + " says the run completed " + std::to_string(sweep.steps) +
                         " steps");
      runs.push_back({std::move(metrics), *result});
    }
    report.configurations.push_back(summarise(sweep.configurations[c], runs, sweep.checkpoints));
  }
  return report;
}

std::string report_markdown(const SweepReport& r) {
  std::string header = "| Configuration | Seeds |", rule = "|---|---:|";
  for (const int64_t step : r.checkpoints) {
    const std::string at = plot::compact_number(static_cast<double>(step));
    header += " N " + at + " | R " + at + " |";
    rule += "---:|---:|";
  }
  header += " Hover survival (mean / median / min) | Hover error m (mean / median / min) | xy |\n";
  rule += "---:|---:|---:|\n";
  std::string table = header + rule;
  for (const auto& c : r.configurations) {
    std::string row = "| " + table_cell(c.label) + " | " + std::to_string(c.seeds_complete) + "/" + std::to_string(r.seeds) + " |";
    for (size_t i = 0; i < r.checkpoints.size(); ++i)
      row += " " + format("%.1f", c.length_at[i]) + " | " + format("%.1f", c.return_at[i]) + " |";
    const auto& h = c.hover_survival;
    row += h.count ? " " + format("%.0f %%", 100 * h.mean) + " / " + format("%.0f %%", 100 * h.median) + " / " +
                         format("%.0f %%", 100 * h.min) + " |"
                   : " – |";
    // ∞: no seed had a survivor; –: nothing to show (no run yet, or results from before the xy column).
    const auto error_cell = [&](const SeedStatistics& e) -> std::string {
      if (e.count == 0) return c.seeds_complete && c.hover_error_m.count == 0 ? " ∞ |" : " – |";
      std::string cell = " " + format("%.3f", e.mean) + " / " + format("%.3f", e.median) + " / " + format("%.3f", e.min);
      if (e.count < c.seeds_complete) cell += " (" + std::to_string(e.count) + " seeds with survivors)";
      return cell + " |";
    };
    table += row + error_cell(c.hover_error_m) + error_cell(c.hover_error_xy_m) + "\n";
  }
  table += "\nN: episode length in steps (of " + std::to_string(r.episode_steps) +
           "), R: return; both from the evaluation at that step (deterministic policy, training initial "
           "distribution, target reward weights), mean over seeds. Hover: the final policy flies 20 s from a level "
           "start at the origin; survival is the fraction of flights that stay inside the position limit, error the "
           "mean distance from the origin over the last 10 s of the surviving flights (∞: none survived), xy the same "
           "in the xy-plane (the paper's real-flight column); per seed, then mean / median / minimum over seeds.\n";
  if (!r.evaluated_under.empty())
    table += "\nEvaluations and hover tests fly with `" + r.evaluated_under +
             "` applied on top of each configuration's training settings.\n";
  return table;
}

plot::Figure learning_curve_figure(const SweepReport& r) {
  plot::Figure f;
  f.title = "Learning curves: mean and standard deviation over seeds";
  plot::Panel length{"Episode length", "environment steps", "episode length [steps]", {}};
  plot::Panel ret{"Return", "environment steps", "return", {}};
  for (const auto& c : r.configurations) {
    if (c.curve.empty()) continue;
    plot::Series l{c.label, {}, {}, {}, {}}, g{c.label, {}, {}, {}, {}};
    for (const auto& p : c.curve) {
      const double x = static_cast<double>(p.step);
      l.x.push_back(x), l.y.push_back(p.length_mean), l.lower.push_back(p.length_mean - p.length_std),
          l.upper.push_back(p.length_mean + p.length_std);
      g.x.push_back(x), g.y.push_back(p.return_mean), g.lower.push_back(p.return_mean - p.return_std),
          g.upper.push_back(p.return_mean + p.return_std);
    }
    length.series.push_back(std::move(l));
    ret.series.push_back(std::move(g));
  }
  f.panels = {std::move(length), std::move(ret)};
  return f;
}

}  // namespace rotorlab
