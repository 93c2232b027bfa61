#pragma once
// A sweep on this machine: every run not yet complete as its own `rotorlab sweep task`
// process (which trains with `rotorlab train`), `jobs` at a time, with the progress
// line. Ctrl-C (or SIGTERM) stops the running trainings at a checkpoint and returns; a
// killed runner takes its children with it (they checkpoint too). Running the same sweep
// again continues where it stopped and never redoes a complete run.
#include <filesystem>
#include <string>

#include "core/sweep/sweep_definition.hpp"

namespace rotorlab {

struct LocalSweepResult {
  size_t complete = 0, failed = 0, skipped = 0;  // skipped: run by another process meanwhile
  bool interrupted = false;
};

LocalSweepResult run_sweep_locally(const std::filesystem::path& sweep_dir, const SweepDefinition& sweep, int jobs,
                                   const std::string& rotorlab);

}  // namespace rotorlab
