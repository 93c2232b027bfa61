#include "core/sweep/run_task.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "core/rl/checkpoint.hpp"
#include "core/rl/evaluation.hpp"
#include "core/sweep/child_process.hpp"
#include "core/sweep/run_files.hpp"
#include "core/run/run_lock.hpp"
#include "core/util/atomic_file.hpp"

namespace rotorlab {

namespace fs = std::filesystem;

namespace {

constexpr int kRunningElsewhere = 75;  // EX_TEMPFAIL: try again later
constexpr int kInterrupted = 130;      // as `rotorlab train` after Ctrl-C

std::atomic<pid_t> training_pid{0};
std::atomic<int> task_stop_signal{0};

// Hands Ctrl-C / SIGTERM on to the training, which checkpoints and exits; the task then
// records the interruption. (Under a terminal or Slurm the training usually gets the
// signal itself too; a second copy does no harm.)
void forward_signal(int sig) {
  task_stop_signal = sig;
  const pid_t pid = training_pid;
  if (pid > 0) ::kill(pid, sig);
}

void on_stop_signals() {
  struct sigaction a {};
  a.sa_handler = forward_signal;
  sigemptyset(&a.sa_mask);
  ::sigaction(SIGINT, &a, nullptr);
  ::sigaction(SIGTERM, &a, nullptr);
}

void log(const std::string& run, const std::string& message) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof stamp, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  std::fprintf(stderr, "[%s] sweep task %s: %s\n", stamp, run.c_str(), message.c_str());
  std::fflush(stderr);
}

// From here on everything the task and its training print goes to the run's log.
void redirect_output(const fs::path& log_file) {
  fs::create_directories(log_file.parent_path());
  const int fd = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + log_file.string() + ": " + std::strerror(errno));
  std::fflush(stdout);
  std::fflush(stderr);
  ::dup2(fd, STDOUT_FILENO);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
}

std::vector<std::string> train_command(const fs::path& sweep_dir, const SweepDefinition& sweep, size_t run,
                                       const RunFiles& f, const std::string& rotorlab) {
  if (fs::exists(f.checkpoint)) return {rotorlab, "train", "--resume", f.dir.string()};
  // No checkpoint: an earlier attempt that never reached one left nothing resumable, and
  // `train --out` refuses a folder with run files in it. The folder is the sweep's own;
  // what is not a regular file is left for train to refuse (and the failure to say so).
  for (const char* name : kTrainRunFiles)
    if (fs::is_regular_file(fs::symlink_status(f.dir / name))) fs::remove(f.dir / name);
  const SweepConfiguration& c = sweep.configuration_of(run);
  const fs::path config = configuration_file(sweep_dir, c);
  write_file_atomically(config.string(), training_config_to_json(c.config).dump(2) + "\n");
  std::vector<std::string> argv = {rotorlab,         "train",
                                   "--out",          f.dir.string(),
                                   "--config",       config.string(),
                                   "--seed",         std::to_string(sweep.seed_of(run)),
                                   "--steps",        std::to_string(sweep.steps),
                                   "--eval-interval", std::to_string(sweep.eval_interval),
                                   "--eval-episodes", std::to_string(sweep.eval_episodes),
                                   "--checkpoint-interval", std::to_string(sweep.checkpoint_interval)};
  if (!sweep.evaluation_overrides.empty()) {
    const fs::path overrides = evaluation_overrides_file(sweep_dir);
    write_file_atomically(overrides.string(), sweep.evaluation_overrides.dump(2) + "\n");
    argv.insert(argv.end(), {"--eval-overrides", overrides.string()});
  }
  return argv;
}

RunResult hover(const SweepDefinition& sweep, const RunFiles& f) {
  const auto td3 = load_checkpoint(f.checkpoint.string());
  if (td3->step() != sweep.steps)
    throw std::runtime_error("the checkpoint is at step " + std::to_string(td3->step()) + ", not " +
                             std::to_string(sweep.steps));
  const EvaluationSetting e = evaluation_setting(td3->config(), sweep.evaluation_overrides);
  const HoverResult h = hover_test(td3->policy(), e.model, e.mdp, sweep.hover_episodes, kHoverSeed);
  return {sweep.steps, sweep.hover_episodes, kHoverSeed, h.survival, h.position_error_m, h.position_error_xy_m};
}

TaskOutcome attempt(const fs::path& sweep_dir, const SweepDefinition& sweep, size_t run, const RunFiles& f,
                    const std::string& rotorlab, const std::string& name) {
  const std::vector<std::string> argv = train_command(sweep_dir, sweep, run, f, rotorlab);
  log(name, argv[2] == "--resume" ? "resuming from its checkpoint" : "training");
  training_pid = start_child(argv);
  const int code = wait_child(training_pid);
  training_pid = 0;
  if (code != 0) {
    const bool interrupted = task_stop_signal != 0 || code == kInterrupted;
    const std::string reason = interrupted ? "interrupted at step " + std::to_string(last_metrics_step(f.metrics)) +
                                                 "; continues from its checkpoint"
                                           : "rotorlab train exited with code " + std::to_string(code) + "; see " +
                                                 f.log.string();
    write_failure(f.failure, {interrupted, reason});
    log(name, reason);
    return interrupted ? TaskOutcome::interrupted : TaskOutcome::failed;
  }
  const RunResult result = hover(sweep, f);
  write_result(f.result, result);
  if (!sweep.keep_checkpoints) fs::remove(f.checkpoint);
  char summary[160];
  std::snprintf(summary, sizeof summary, "complete; hover survival %.1f %%, position error %.3f m (xy %.3f m)",
                100 * result.hover_survival, result.hover_position_error_m, result.hover_position_error_xy_m);
  log(name, summary);
  return TaskOutcome::complete;
}

}  // namespace

int exit_code_of(TaskOutcome outcome) {
  switch (outcome) {
    case TaskOutcome::complete:
    case TaskOutcome::already_complete: return 0;
    case TaskOutcome::running_elsewhere: return kRunningElsewhere;
    case TaskOutcome::interrupted: return kInterrupted;
    case TaskOutcome::failed: return 1;
  }
  return 1;
}

TaskOutcome outcome_of_exit_code(int code) {
  switch (code) {
    case 0: return TaskOutcome::complete;
    case kRunningElsewhere: return TaskOutcome::running_elsewhere;
    case kInterrupted:  // also 128 + SIGINT
    case 128 + SIGTERM: return TaskOutcome::interrupted;
    default: return TaskOutcome::failed;
  }
}

TaskOutcome run_sweep_task(const fs::path& sweep_dir, const SweepDefinition& sweep, size_t run,
                           const std::string& rotorlab) {
  const RunFiles f = run_files(sweep_dir, sweep, run);
  const std::string name = run_name(sweep, run);
  fs::create_directories(f.dir);
  RunLock lock;
  if (!lock.try_acquire(f.lock)) {
    log(name, "another process is running it; leaving it alone");
    return TaskOutcome::running_elsewhere;
  }
  // Checked under the lock: a process that held it may just have finished the run.
  const auto result = read_result(f.result);
  if (result && result->steps == sweep.steps) {
    log(name, "already complete");
    return TaskOutcome::already_complete;
  }
  log(name, "output goes to " + f.log.string());
  redirect_output(f.log);
  on_stop_signals();
  fs::remove(f.failure);
  try {
    return attempt(sweep_dir, sweep, run, f, rotorlab, name);
  } catch (const std::exception& e) {
    write_failure(f.failure, {false, e.what()});
    log(name, std::string("failed: ") + e.what());
    return TaskOutcome::failed;
  }
}

}  // namespace rotorlab
