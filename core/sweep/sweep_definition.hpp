#pragma once
// A sweep as data: which training configurations (each a set of overrides of the
// TrainingConfig JSON, e.g. an ablation switch or a hyperparameter), which seeds, how
// long, and at which steps the results are read off (the paper's 300k and 3M). Read from
// a JSON file the user writes; every mistake is reported as "FILE:LINE: reason".
//
//   {
//     "description": "...",                  optional
//     "steps": 300000,                       training steps of every run
//     "seeds": [1, 2, 3] | {"first": 1, "count": 10},
//     "checkpoints": [100000, 300000],       optional, default [steps]
//     "eval_interval": 10000,                optional, as `rotorlab train`
//     "eval_episodes": 256,                  optional, as `rotorlab train`
//     "hover_episodes": 64,                  optional, hover test of the final policy
//     "checkpoint_interval": 100000,         optional, as `rotorlab train`
//     "keep_checkpoints": true,              optional; false deletes a finished run's
//                                            checkpoint (about 210 bytes per step)
//     "base": {"td3": {...}},                optional, overrides shared by all
//     "evaluation_overrides": {"mdp": {...}}, optional: what the evaluations and the hover
//                                            test fly under, on top of each configuration
//                                            (e.g. rotor delay on for the policy that was
//                                            trained without, as in the paper's flights)
//     "configurations": [
//       {"name": "no_curriculum", "label": "Curriculum", "overrides": {"mdp": {"curriculum": false}}}
//     ]
//   }
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/rl/training_config.hpp"

namespace rotorlab {

// Runs of one sweep (configurations x seeds): each is a folder, a status line and a task.
constexpr int64_t kMaxSweepRuns = 100000;

struct SweepError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SweepConfiguration {
  std::string name;           // directory name: letters, digits, '_', '-', '.'
  std::string label;          // the report's row title; defaults to the name
  nlohmann::json overrides;   // as written, merged onto the sweep's base
  TrainingConfig config;      // defaults + base + overrides, total_steps = the sweep's steps
};

struct SweepDefinition {
  std::string description;
  int64_t steps = 0;
  std::vector<uint64_t> seeds;
  std::vector<int64_t> checkpoints;
  int64_t eval_interval = 10000;
  int eval_episodes = 256;
  int hover_episodes = 64;
  int64_t checkpoint_interval = 100000;
  bool keep_checkpoints = true;
  nlohmann::json base = nlohmann::json::object();
  nlohmann::json evaluation_overrides = nlohmann::json::object();
  std::vector<SweepConfiguration> configurations;

  // Runs are numbered configuration-major: run i is configuration i / seeds.size() with
  // seed seeds[i % seeds.size()] (the Slurm array index).
  size_t run_count() const { return configurations.size() * seeds.size(); }
  const SweepConfiguration& configuration_of(size_t run) const { return configurations.at(run / seeds.size()); }
  uint64_t seed_of(size_t run) const { return seeds.at(run % seeds.size()); }
};

// `source` names the text in messages (the file path).
SweepDefinition parse_sweep(const std::string& text, const std::string& source);
SweepDefinition load_sweep_file(const std::string& path);

// The definition with every default spelled out and the seeds as a list; parsing it
// gives the same definition, and two sweeps are the same sweep when these are equal.
nlohmann::json sweep_to_json(const SweepDefinition& sweep);

}  // namespace rotorlab
