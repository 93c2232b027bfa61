#pragma once
// A sweep on a Slurm cluster: the runs that are left go out as one job array (sbatch
// --array), each array task runs `rotorlab sweep task DIR --index $SLURM_ARRAY_TASK_ID`
// into the shared output folder. The folder records what was submitted, so status can
// ask the queue about exactly those jobs.
#include <filesystem>
#include <string>
#include <vector>

#include "core/sweep/run_status.hpp"

namespace rotorlab {

// Passed through to sbatch; empty strings are left to the cluster's defaults.
struct SlurmOptions {
  std::string partition, time, mem;
  int cpus_per_task = 2;  // `rotorlab train` updates its twin critics on two threads
};

// "0-3,7,9-10": the compact --array list of increasing indices.
std::string array_spec(const std::vector<size_t>& indices);

// Submits the runs as one job array and records the submission; returns the job id.
// Throws SweepError with sbatch's own message when the submission is refused.
std::string submit_array(const std::filesystem::path& sweep_dir, const std::vector<size_t>& runs,
                         const SlurmOptions& options, const std::string& rotorlab);

// The array tasks of this sweep's submissions that Slurm still knows (pending, running,
// completing). Empty when nothing was submitted. `error` says why the queue could not
// be read (no squeue here, controller down); the files alone still tell done/failed.
SlurmQueue slurm_queue(const std::filesystem::path& sweep_dir, std::string& error);

}  // namespace rotorlab
