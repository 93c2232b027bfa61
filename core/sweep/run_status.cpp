#include "core/sweep/run_status.hpp"

#include "core/sweep/run_files.hpp"
#include "core/run/run_lock.hpp"

namespace rotorlab {

namespace fs = std::filesystem;

const char* name_of(RunState state) {
  switch (state) {
    case RunState::pending: return "pending";
    case RunState::running: return "running";
    case RunState::done: return "done";
    case RunState::failed: return "failed";
  }
  return "?";
}

RunStatus run_status(const fs::path& sweep_dir, const SweepDefinition& sweep, size_t run, const SlurmQueue& queue) {
  const RunFiles f = run_files(sweep_dir, sweep, run);
  RunStatus s;
  std::string problem;
  const auto result = read_result(f.result, &problem);
  if (result && result->steps == sweep.steps) {
    // Its learning curve must be whole too: the report reads it.
    const int64_t last = last_metrics_step(f.metrics);
    s.state = last == sweep.steps ? RunState::done : RunState::failed;
    s.step = sweep.steps;
    if (last != sweep.steps)
      s.detail = "its result.json says it is complete, but " + f.metrics.string() +
                 (last == 0 ? " holds no evaluation" : " ends at step " + std::to_string(last)) +
                 " (edited or emptied?); remove result.json to run this seed again";
    return s;
  }
  s.step = last_metrics_step(f.metrics);
  const auto queued = queue.find(run);
  if (RunLock::held(f.lock)) {
    s.state = RunState::running;
    if (queued != queue.end()) s.detail = "Slurm job " + queued->second.job;
    return s;
  }
  if (queued != queue.end()) {
    // Between Slurm starting the task and the task taking the lock, or a task that is
    // completing: the queue's word decides.
    const std::string& q = queued->second.state;
    s.queued = q == "PENDING" || q == "REQUEUED" || q == "SUSPENDED";
    s.state = s.queued ? RunState::pending : RunState::running;
    s.detail = "Slurm job " + queued->second.job + " " + q;
    return s;
  }
  // A result that does not fit the sweep is reported as what it is, not as a killed run.
  if (result) {
    s.state = RunState::failed;
    s.detail = "its result.json is for " + std::to_string(result->steps) + " steps, but sweep.json says " +
               std::to_string(sweep.steps) + " (was sweep.json edited?)";
    return s;
  }
  if (!problem.empty()) {
    s.state = RunState::failed;
    s.detail = problem + "; remove it to run this seed again";
    return s;
  }
  if (const auto failure = read_failure(f.failure)) {
    s.state = failure->interrupted ? RunState::pending : RunState::failed;
    s.detail = failure->reason;
    return s;
  }
  // Training wrote metrics, yet nobody holds the lock and nothing says why it stopped:
  // the process was killed without a chance to say so (out of memory, a lost node).
  if (fs::exists(f.metrics)) {
    s.state = RunState::failed;
    s.detail = "stopped without a result or a reason (killed?); see " + f.log.string();
  }
  return s;
}

std::vector<RunStatus> sweep_status(const fs::path& sweep_dir, const SweepDefinition& sweep, const SlurmQueue& queue) {
  std::vector<RunStatus> out;
  for (size_t run = 0; run < sweep.run_count(); ++run) out.push_back(run_status(sweep_dir, sweep, run, queue));
  return out;
}

SweepCounts count_runs(const std::vector<RunStatus>& status, const SweepDefinition& sweep) {
  SweepCounts c;
  for (const auto& s : status) {
    switch (s.state) {
      case RunState::pending: ++c.pending; break;
      case RunState::running: ++c.running; break;
      case RunState::done: ++c.done; break;
      case RunState::failed: ++c.failed; break;
    }
    c.steps_done += s.step;
  }
  c.steps_total = static_cast<int64_t>(status.size()) * sweep.steps;
  return c;
}

}  // namespace rotorlab
