#pragma once
// Where a sweep keeps its files, and what one run's files say about it. Everything lives
// in the sweep's output folder, shared by the local runner and every Slurm task:
//   DIR/sweep.json                       the definition (normalised), fixed at the first run
//   DIR/evaluation_overrides.json        what evaluations fly under (when the sweep says)
//   DIR/runs/NAME/training_config.json   the configuration's TrainingConfig (seed per run)
//   DIR/runs/NAME/seed_S/                one run: the `rotorlab train` directory, plus
//     result.json    written last and atomically: this run is complete
//     failure.json   why the last attempt ended without a result
//     lock           held by the process that runs it (see run_lock.hpp)
//   DIR/logs/NAME-seed_S.log             the run's output, every attempt appended
//   DIR/slurm/                           job script, submissions, Slurm's own output
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/run/run_folder.hpp"
#include "core/run/run_metrics.hpp"
#include "core/sweep/sweep_definition.hpp"

namespace rotorlab {

struct RunFiles {
  std::filesystem::path dir, result, failure, lock, log, metrics, checkpoint;
};

std::filesystem::path sweep_file(const std::filesystem::path& sweep_dir);
// Fixes `sweep` as the sweep of `sweep_dir` (creating it), or checks that the folder
// already holds this same sweep: results of two different sweeps must never mix.
void init_sweep_dir(const std::filesystem::path& sweep_dir, const SweepDefinition& sweep);
// The sweep a folder holds; throws SweepError when it holds none.
SweepDefinition load_sweep_dir(const std::filesystem::path& sweep_dir);
std::filesystem::path evaluation_overrides_file(const std::filesystem::path& sweep_dir);
std::filesystem::path configuration_file(const std::filesystem::path& sweep_dir, const SweepConfiguration& c);
RunFiles run_files(const std::filesystem::path& sweep_dir, const SweepDefinition& sweep, size_t run);
std::string run_name(const SweepDefinition& sweep, size_t run);  // "no_curriculum/seed_3"

// The hover test of a run's final policy (the simulation stand-in for the paper's real
// flights); its presence marks the run complete.
struct RunResult {
  int64_t steps = 0;
  int hover_episodes = 0;
  uint64_t hover_seed = 0;
  double hover_survival = 0;
  double hover_position_error_m = 0;     // infinite when no episode survived
  double hover_position_error_xy_m = 0;  // the same in the xy-plane (the paper's flight column); NaN in
                                         // results written before it was recorded
};
void write_result(const std::filesystem::path& path, const RunResult& result);
// Empty when the file is missing or unreadable (a run is complete only with a result);
// for a file that exists but is damaged or holds impossible values (a survival outside
// [0, 1]), `problem` says what is wrong with it.
std::optional<RunResult> read_result(const std::filesystem::path& path, std::string* problem = nullptr);

struct RunFailure {
  bool interrupted = false;  // stopped by a signal (Ctrl-C, scancel, time limit): resumable
  std::string reason;
};
void write_failure(const std::filesystem::path& path, const RunFailure& failure);
std::optional<RunFailure> read_failure(const std::filesystem::path& path);

}  // namespace rotorlab
