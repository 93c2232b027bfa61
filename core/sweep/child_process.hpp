#pragma once
// Starting the programs a sweep is made of (`rotorlab train`, `rotorlab sweep task`,
// sbatch, squeue) without a shell, so paths with spaces or quotes need no escaping.
#include <sys/types.h>

#include <string>
#include <vector>

namespace rotorlab {

// Starts argv[0] (a path, or a name looked up in PATH) with stdout and stderr appended
// to `log` (empty: inherited). The child receives SIGTERM when its parent dies, so a
// killed runner never leaves orphaned training behind. Throws if it cannot start.
pid_t start_child(const std::vector<std::string>& argv, const std::string& log = {});

// Waits for the child; returns its exit code, or 128 + signal if a signal ended it.
// Retries when a signal handler interrupts the wait.
int wait_child(pid_t pid);

// Like wait_child without blocking: -1 while the child still runs.
int poll_child(pid_t pid);

// Runs the program to completion and returns its exit code; stdout goes to `output`,
// stderr is appended to it when `merge_stderr` (for error messages).
int run_program(const std::vector<std::string>& argv, std::string& output, bool merge_stderr = true);

// This executable's absolute path (to start its own subcommands, also from Slurm jobs).
std::string this_executable();

}  // namespace rotorlab
