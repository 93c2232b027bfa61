#pragma once
// One (configuration, seed) of a sweep, start to finish: what `rotorlab sweep task`
// does, for the local runner and as a Slurm array task alike. Trains with a `rotorlab
// train` process (resuming from its checkpoint if an earlier attempt left one), then
// flies the final policy through the hover test and writes result.json, the mark of a
// complete run. Holds the run's lock throughout; Ctrl-C, scancel and Slurm's time limit
// (SIGINT/SIGTERM) reach the training, which saves its checkpoint before it stops.
#include <filesystem>
#include <string>

#include "core/sweep/sweep_definition.hpp"

namespace rotorlab {

enum class TaskOutcome { complete, already_complete, running_elsewhere, interrupted, failed };

// The exit code `rotorlab sweep task` ends with for each outcome, and back.
int exit_code_of(TaskOutcome outcome);
TaskOutcome outcome_of_exit_code(int code);

// The hover test's seed: `rotorlab eval`'s default (12345 for the episodes, + 1 for the
// hover test), so `rotorlab eval --checkpoint RUN --episodes N` repeats a run's result.
constexpr uint64_t kHoverSeed = 12346;

// `rotorlab` is the executable that trains (this one, normally). The run's output,
// including the training's, is appended to its log file.
TaskOutcome run_sweep_task(const std::filesystem::path& sweep_dir, const SweepDefinition& sweep, size_t run,
                           const std::string& rotorlab);

}  // namespace rotorlab
