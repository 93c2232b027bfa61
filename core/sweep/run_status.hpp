#pragma once
// What each run of a sweep is doing, from its files, its lock and (for a Slurm sweep)
// the queue: the one classification behind `sweep status`, the progress line and the
// choice of what `sweep run` still has to start.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/sweep/sweep_definition.hpp"

namespace rotorlab {

enum class RunState {
  pending,  // not started, queued, or interrupted (resumes from its checkpoint)
  running,  // a process holds the run's lock, or Slurm runs its task
  done,     // result.json is there
  failed,   // the last attempt ended without a result and was not interrupted
};
const char* name_of(RunState state);

struct RunStatus {
  RunState state = RunState::pending;
  int64_t step = 0;    // training steps evaluated so far
  bool queued = false;  // waiting in the Slurm queue
  std::string detail;   // why it failed, "Slurm job 12_3 PENDING", ...
};

// Slurm's state of a run's array task by run index ("PENDING", "RUNNING", ...) and the
// task's job id, for the runs that are in the queue.
struct QueuedTask {
  std::string job;  // "12_3"
  std::string state;
};
using SlurmQueue = std::map<size_t, QueuedTask>;

RunStatus run_status(const std::filesystem::path& sweep_dir, const SweepDefinition& sweep, size_t run,
                     const SlurmQueue& queue = {});
std::vector<RunStatus> sweep_status(const std::filesystem::path& sweep_dir, const SweepDefinition& sweep,
                                    const SlurmQueue& queue = {});

struct SweepCounts {
  size_t pending = 0, running = 0, done = 0, failed = 0;
  int64_t steps_done = 0, steps_total = 0;  // over all runs, for the ETA
};
SweepCounts count_runs(const std::vector<RunStatus>& status, const SweepDefinition& sweep);

}  // namespace rotorlab
