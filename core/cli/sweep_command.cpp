// `rotorlab sweep`: many training runs as one experiment (configurations x seeds), on
// this machine or as a Slurm job array, and the paper-style table and figure from them.
//   sweep run FILE --out DIR [--jobs N]       every run not yet complete, here
//   sweep run FILE --out DIR --slurm [...]    the same runs as one sbatch --array
//   sweep status DIR                          pending, running, done, failed
//   sweep report DIR                          Markdown table + learning-curve SVG
//   sweep task DIR --index I                  one run (what each array task executes)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/cli/commands.hpp"
#include "core/cli/number_options.hpp"
#include "core/cli/output_file.hpp"
#include "core/sweep/child_process.hpp"
#include "core/sweep/local_runner.hpp"
#include "core/sweep/run_files.hpp"
#include "core/sweep/run_status.hpp"
#include "core/sweep/run_task.hpp"
#include "core/sweep/slurm.hpp"
#include "core/sweep/sweep_progress.hpp"
#include "core/sweep/sweep_report.hpp"
#include "core/util/atomic_file.hpp"

namespace rotorlab::cli {
namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::string file, out;
  int jobs = 0;
  bool slurm = false, wait = false;
  SlurmOptions slurm_options;
};

// What `sweep run` must still start: not complete, not running, not queued in Slurm.
std::vector<size_t> runs_to_start(const std::vector<RunStatus>& status) {
  std::vector<size_t> runs;
  for (size_t i = 0; i < status.size(); ++i)
    if ((status[i].state == RunState::pending && !status[i].queued) || status[i].state == RunState::failed)
      runs.push_back(i);
  return runs;
}

SlurmQueue queue_or_warn(const fs::path& dir) {
  std::string error;
  SlurmQueue queue = slurm_queue(dir, error);
  if (!error.empty()) std::fprintf(stderr, "warning: cannot read the Slurm queue (%s); status from files only\n", error.c_str());
  return queue;
}

// Follows a submitted sweep until nothing is queued or running; 0 when all are done.
// While the queue cannot be read it keeps waiting: without the queue, queued runs
// would look like runs that never started.
int wait_for_slurm(const fs::path& dir, const SweepDefinition& sweep) {
  SweepProgress progress;
  for (;; std::this_thread::sleep_for(std::chrono::seconds(1))) {
    std::string error;
    const SlurmQueue queue = slurm_queue(dir, error);
    if (!error.empty()) {
      std::fprintf(stderr, "warning: cannot read the Slurm queue (%s); still waiting\n", error.c_str());
      continue;
    }
    const auto status = sweep_status(dir, sweep, queue);
    const SweepCounts c = count_runs(status, sweep);
    progress.show(c);
    const bool queued = std::any_of(status.begin(), status.end(), [](const RunStatus& s) { return s.queued; });
    if (c.running == 0 && !queued) {
      progress.finish();
      return c.done == sweep.run_count() ? 0 : 1;
    }
  }
}

void run_sweep(const RunOptions& o) {
  // A SweepError (bad file, a folder holding another sweep) ends the command like any
  // bad input: main prints it and exits with 1.
  const SweepDefinition sweep = load_sweep_file(o.file);
  init_sweep_dir(o.out, sweep);
  const fs::path dir = fs::absolute(o.out);
  const std::string rotorlab = this_executable();
  if (!o.slurm) {
    const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const LocalSweepResult r = run_sweep_locally(dir, sweep, jobs, rotorlab);
    if (r.interrupted) {
      std::printf("interrupted; the runs stopped at a checkpoint. Continue with the same command.\n");
      std::exit(130);
    }
    if (r.failed) throw CommandError(std::to_string(r.failed) + " run(s) failed; see rotorlab sweep status " + dir.string());
    std::printf("sweep complete; the table and figure: rotorlab sweep report %s\n", dir.string().c_str());
    return;
  }
  const auto status = sweep_status(dir, sweep, queue_or_warn(dir));
  const std::vector<size_t> runs = runs_to_start(status);
  const SweepCounts c = count_runs(status, sweep);
  if (runs.empty()) {
    std::printf("nothing to submit: %zu done, %zu running, %zu queued\n", c.done, c.running, c.pending);
  } else {
    const std::string job = submit_array(dir, runs, o.slurm_options, rotorlab);
    std::printf("submitted %zu run(s) as Slurm job array %s (tasks %s); %zu already done\n", runs.size(), job.c_str(),
                array_spec(runs).c_str(), c.done);
  }
  std::fflush(stdout);
  if (o.wait && wait_for_slurm(dir, sweep) != 0)
    throw CommandError("not every run completed; see rotorlab sweep status " + dir.string());
}

void show_status(const std::string& where) {
  const fs::path dir = fs::absolute(where);
  const SweepDefinition sweep = load_sweep_dir(dir);
  const auto status = sweep_status(dir, sweep, queue_or_warn(dir));
  const SweepCounts c = count_runs(status, sweep);
  const auto queued = std::count_if(status.begin(), status.end(), [](const RunStatus& s) { return s.queued; });
  std::printf("%s: %zu runs: %zu done, %zu running, %zu pending, %zu failed", dir.c_str(), status.size(), c.done,
              c.running, c.pending, c.failed);
  if (queued) std::printf(" (%ld of them in the Slurm queue)", static_cast<long>(queued));
  std::printf("\n");
  // Running, failed and interrupted runs one per line; untouched and queued ones are
  // only counted (a paper-size sweep has hundreds).
  for (size_t run = 0; run < status.size(); ++run) {
    const RunStatus& s = status[run];
    if (s.state == RunState::done || s.queued || (s.state == RunState::pending && s.detail.empty())) continue;
    std::printf("  %-8s %-32s step %7lld/%lld  %s\n", name_of(s.state), run_name(sweep, run).c_str(),
                static_cast<long long>(s.step), static_cast<long long>(sweep.steps), s.detail.c_str());
  }
  if (c.failed) std::printf("resubmit the failed runs alone with the same rotorlab sweep run command\n");
}

void write_report(const std::string& where, std::string markdown, std::string figure) {
  const fs::path dir = fs::absolute(where);
  const SweepDefinition sweep = load_sweep_dir(dir);
  const SweepReport report = build_report(dir, sweep);
  if (markdown.empty()) markdown = (dir / "report.md").string();
  if (figure.empty()) figure = (dir / "learning_curves.svg").string();
  check_replaceable(markdown, "--markdown", "sweep report", kReportStart);
  check_replaceable(figure, "--figure", "SVG figure", kSvgStart);
  const std::string table = report_markdown(report);
  write_file_atomically(markdown, table);
  write_file_atomically(figure, plot::render_svg(learning_curve_figure(report)));
  std::printf("%s\nwrote %s and %s\n", table.c_str(), markdown.c_str(), figure.c_str());
}

void run_task(const std::string& where, size_t index) {
  const fs::path dir = fs::absolute(where);
  const SweepDefinition sweep = load_sweep_dir(dir);
  if (index >= sweep.run_count())
    throw CommandError("--index " + std::to_string(index) + " is out of range: the sweep has " +
                       std::to_string(sweep.run_count()) + " runs (0 to " + std::to_string(sweep.run_count() - 1) + ")");
  const int code = exit_code_of(run_sweep_task(dir, sweep, index, this_executable()));
  if (code != 0) std::exit(code);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto* sweep = app.add_subcommand("sweep", "Run many trainings (configurations x seeds) here or on Slurm, and report");
  sweep->require_subcommand(1);

  static RunOptions o;
  auto* run = sweep->add_subcommand("run", "Run every (configuration, seed) of a sweep file not yet complete");
  run->add_option("file", o.file, "Sweep definition (JSON; see sweeps/paper_ablation.json)")->required();
  run->add_option("--out", o.out, "Output folder (shared by all runs; reuse it to continue)")->required();
  run->add_option("--jobs", o.jobs, "Runs at once on this machine (default: one per core)")->check(whole_number(1, 1024));
  auto* slurm = run->add_flag("--slurm", o.slurm, "Submit the runs as one Slurm job array instead");
  run->add_option("--partition", o.slurm_options.partition, "sbatch --partition")->needs(slurm);
  run->add_option("--time", o.slurm_options.time, "sbatch --time, per run (e.g. 30 or 1:00:00)")->needs(slurm);
  run->add_option("--mem", o.slurm_options.mem, "sbatch --mem, per run (e.g. 2G)")->needs(slurm);
  run->add_option("--cpus-per-task", o.slurm_options.cpus_per_task, "sbatch --cpus-per-task")
      ->check(whole_number(1, 1024))
      ->needs(slurm);
  run->add_flag("--wait", o.wait, "Follow the submitted runs until they end")->needs(slurm);
  run->callback([] {
    if (o.slurm && o.jobs) throw CommandError("--jobs is for local runs; Slurm decides how many run at once");
    run_sweep(o);
  });

  static std::string status_dir;
  auto* status = sweep->add_subcommand("status", "Show which runs are pending, running, done and failed");
  status->add_option("dir", status_dir, "Sweep output folder")->required();
  status->callback([] { show_status(status_dir); });

  static std::string report_dir, markdown, figure;
  auto* report = sweep->add_subcommand("report", "Write the ablation table (Markdown) and learning curves (SVG)");
  report->add_option("dir", report_dir, "Sweep output folder")->required();
  report->add_option("--markdown", markdown, "Table file (default DIR/report.md)");
  report->add_option("--figure", figure, "Figure file (default DIR/learning_curves.svg)");
  report->callback([] { write_report(report_dir, markdown, figure); });

  static std::string task_dir;
  static size_t index = 0;
  auto* task = sweep->add_subcommand("task", "Run one (configuration, seed) of a sweep folder (each Slurm array task)");
  task->add_option("dir", task_dir, "Sweep output folder")->required();
  task->add_option("--index", index, "Run number (the array index)")->required()->check(whole_number(0, kMaxSweepRuns - 1));
  task->callback([] { run_task(task_dir, index); });
}

}  // namespace rotorlab::cli
