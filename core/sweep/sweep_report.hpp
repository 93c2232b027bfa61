#pragma once
// The paper's ablation table and learning curves from a sweep's complete runs: per
// configuration, episode length and return at each checkpoint (mean over seeds), the
// hover test of the final policies (mean, median and minimum over seeds, the simulation
// stand-in for the paper's real flights), and the evaluations over training as mean and
// standard deviation over seeds.
#include <filesystem>
#include <string>
#include <vector>

#include "core/plot/svg_figure.hpp"
#include "core/sweep/sweep_definition.hpp"

namespace rotorlab {

struct SeedStatistics {
  size_t count = 0;  // seeds with a finite value
  double mean = 0, median = 0, min = 0;
};
SeedStatistics seed_statistics(std::vector<double> values);  // non-finite values are left out

struct CurvePoint {
  int64_t step = 0;
  double length_mean = 0, length_std = 0, return_mean = 0, return_std = 0;  // over seeds
};

struct ConfigurationSummary {
  std::string label;
  size_t seeds_complete = 0;
  std::vector<double> length_at, return_at;  // per checkpoint, mean over seeds (NaN: no run)
  SeedStatistics hover_survival, hover_error_m, hover_error_xy_m;
  std::vector<CurvePoint> curve;             // steps every complete seed evaluated
};

struct SweepReport {
  std::vector<int64_t> checkpoints;
  size_t seeds = 0;  // per configuration in the definition
  int episode_steps = 0;
  std::string evaluated_under;  // the sweep's evaluation overrides as JSON, empty if none
  std::vector<ConfigurationSummary> configurations;
};

// Reads every complete run (result.json present); incomplete runs are left out and the
// table says how many seeds each row has.
SweepReport build_report(const std::filesystem::path& sweep_dir, const SweepDefinition& sweep);

std::string report_markdown(const SweepReport& report);
plot::Figure learning_curve_figure(const SweepReport& report);

}  // namespace rotorlab
