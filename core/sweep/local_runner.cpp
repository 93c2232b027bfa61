#include "core/sweep/local_runner.hpp"

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <thread>

#include "core/sweep/child_process.hpp"
#include "core/sweep/run_files.hpp"
#include "core/sweep/run_status.hpp"
#include "core/sweep/run_task.hpp"
#include "core/sweep/sweep_progress.hpp"

namespace rotorlab {

namespace fs = std::filesystem;

namespace {

std::atomic<int> stop_signal{0};
void on_stop(int sig) { stop_signal = sig; }

}  // namespace

LocalSweepResult run_sweep_locally(const fs::path& sweep_dir, const SweepDefinition& sweep, int jobs,
                                   const std::string& rotorlab) {
  std::vector<RunStatus> status = sweep_status(sweep_dir, sweep);
  // Seed by seed across the configurations, so a sweep stopped half way has comparable
  // rows (every configuration with about as many seeds), not some rows complete.
  std::deque<size_t> todo;
  const size_t seeds = sweep.seeds.size();
  for (size_t s = 0; s < seeds; ++s)
    for (size_t c = 0; c < sweep.configurations.size(); ++c) {
      const size_t run = c * seeds + s;
      if (status[run].state == RunState::done) continue;
      todo.push_back(run);
      status[run].state = RunState::pending;  // failed or interrupted before: tried again now
    }
  std::printf("%zu runs (%zu configurations x %zu seeds): %zu complete, %zu to run, %d at a time\n", sweep.run_count(),
              sweep.configurations.size(), sweep.seeds.size(), sweep.run_count() - todo.size(), todo.size(), jobs);
  std::fflush(stdout);

  struct sigaction a {}, old_int {}, old_term {};
  a.sa_handler = on_stop;
  sigemptyset(&a.sa_mask);
  ::sigaction(SIGINT, &a, &old_int);
  ::sigaction(SIGTERM, &a, &old_term);

  LocalSweepResult result;
  std::map<pid_t, size_t> running;
  std::vector<std::string> failures;
  SweepProgress progress;
  bool forwarded = false;
  while (!running.empty() || (!todo.empty() && !stop_signal)) {
    while (!stop_signal && static_cast<int>(running.size()) < jobs && !todo.empty()) {
      const size_t run = todo.front();
      todo.pop_front();
      const RunFiles f = run_files(sweep_dir, sweep, run);
      fs::create_directories(f.log.parent_path());
      running[start_child({rotorlab, "sweep", "task", sweep_dir.string(), "--index", std::to_string(run)},
                          f.log.string())] = run;
      status[run].state = RunState::running;
    }
    if (stop_signal && !forwarded) {
      // A Ctrl-C on the terminal reached the children already; a signal sent to the
      // runner alone did not.
      for (const auto& [pid, run] : running) ::kill(pid, SIGINT);
      forwarded = true;
    }
    for (auto it = running.begin(); it != running.end();) {
      const int code = poll_child(it->first);
      if (code < 0) {
        ++it;
        continue;
      }
      const size_t run = it->second;
      it = running.erase(it);
      status[run] = run_status(sweep_dir, sweep, run);
      switch (outcome_of_exit_code(code)) {
        case TaskOutcome::complete:
        case TaskOutcome::already_complete: ++result.complete; break;
        case TaskOutcome::running_elsewhere: ++result.skipped; break;
        case TaskOutcome::interrupted: result.interrupted = true; break;
        case TaskOutcome::failed:
          ++result.failed;
          status[run].state = RunState::failed;
          failures.push_back(run_name(sweep, run) + ": " +
                             (status[run].detail.empty() ? "exit code " + std::to_string(code) : status[run].detail));
          break;
      }
    }
    for (const auto& [pid, run] : running) status[run].step = last_metrics_step(run_files(sweep_dir, sweep, run).metrics);
    progress.show(count_runs(status, sweep));
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  progress.finish();
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  result.interrupted = result.interrupted || stop_signal != 0;
  for (const auto& f : failures) std::printf("failed: %s\n", f.c_str());
  return result;
}

}  // namespace rotorlab
