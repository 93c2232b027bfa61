#include "core/run/folder_run.hpp"

#include <cstdio>
#include <new>

#include "core/nn/policy_header.hpp"
#include "core/rl/checkpoint.hpp"
#include "core/rl/evaluation.hpp"
#include "core/rl/policy_export.hpp"
#include "core/util/atomic_file.hpp"

namespace rotorlab {

namespace fs = std::filesystem;

namespace {

void note_removed(const std::vector<fs::path>& removed, std::vector<std::string>& notes) {
  for (const fs::path& path : removed) notes.push_back("removed " + path.string() + ", left by an interrupted write");
}

}  // namespace

FolderRun::FolderRun(std::unique_ptr<RunFolder> folder, std::unique_ptr<Trainer> trainer, std::string run_id,
                     RunSchedule schedule, double earlier_seconds)
    : folder_(std::move(folder)),
      trainer_(std::move(trainer)),
      run_id_(std::move(run_id)),
      schedule_(std::move(schedule)),
      run_(*trainer_, schedule_.eval_interval, evaluation_setting(trainer_->config(), schedule_.eval_overrides),
           schedule_.until_flying),
      metrics_(folder_->file("metrics.csv")),
      earlier_seconds_(earlier_seconds) {}

std::unique_ptr<FolderRun> FolderRun::start(const fs::path& dir, const TrainingConfig& config, const RunSchedule& schedule) {
  evaluation_setting(config, schedule.eval_overrides);  // bad overrides are refused before anything is written
  auto folder = std::make_unique<RunFolder>(dir);
  std::vector<std::string> notes;
  if (folder->clear_for_new_run())
    notes.push_back("replaced the files of a run in " + dir.string() + " that was stopped before its first checkpoint");
  note_removed(folder->remove_stale_temporaries(), notes);
  std::unique_ptr<Trainer> trainer;
  try {
    trainer = make_trainer(config);
  } catch (const std::bad_alloc&) {
    throw RunFolderError("not enough memory for this run: its replay buffer holds total_steps = " +
                         std::to_string(config.total_steps) + " transitions (about 260 bytes each)");
  }
  // What would fail only when the trained policy is written, fails now.
  try {
    write_policy_header(policy_header_info(*trainer));
  } catch (const std::invalid_argument& e) {
    throw RunFolderError(std::string("this run could not write its policy.h (") + e.what() +
                         "); fix the model or configuration: nothing was trained");
  }
  // run.json first: from here on the folder is a run's, which a new train may start again.
  const std::string id = new_run_id();
  write_run_json(folder->file("run.json"), id, schedule);
  write_file_atomically(folder->file("config.json").string(), training_config_to_json(config).dump(2) + "\n");
  write_file_atomically(folder->file("metrics.csv").string(), kMetricsHeader);
  std::unique_ptr<FolderRun> run(new FolderRun(std::move(folder), std::move(trainer), id, schedule, 0));
  run->notes_ = std::move(notes);
  return run;
}

std::unique_ptr<FolderRun> FolderRun::resume(const fs::path& dir) {
  auto folder = std::make_unique<RunFolder>(dir);
  std::vector<std::string> notes;
  note_removed(folder->remove_stale_temporaries(), notes);
  const fs::path checkpoint = folder->file("checkpoint");
  if (!fs::exists(fs::symlink_status(checkpoint))) {
    std::string why = "nothing to resume: " + checkpoint.string() + " does not exist";
    try {
      read_run_json(folder->file("run.json"));
      why += "; the run was stopped before its first checkpoint: start it again with the train command that "
             "started it (--out " + dir.string() + "), which replaces what it left";
    } catch (const RunFolderError&) {
    }
    throw RunFolderError(why);
  }
  folder->check_resumable();
  RunJson run_json;
  try {
    run_json = read_run_json(folder->file("run.json"));
  } catch (const RunFolderError& e) {
    throw RunFolderError(std::string("cannot resume: ") + e.what());
  }
  std::string record_bytes;
  std::unique_ptr<Trainer> trainer = load_checkpoint(checkpoint.string(), &record_bytes);
  const RunRecord record = read_run_record(record_bytes, run_json);
  if (record.run_id != run_json.run_id)
    throw RunFolderError("cannot resume: " + checkpoint.string() + " belongs to another run (run id \"" + record.run_id +
                         "\", this folder's run.json says \"" + run_json.run_id +
                         "\"); put back this run's checkpoint, or resume the other run in its own folder");
  check_config_unchanged(folder->file("config.json"), trainer->config());
  const fs::path metrics = folder->file("metrics.csv");
  if (!starts_with_fingerprint(metrics, record.metrics))
    throw RunFolderError("cannot resume: " + metrics.string() + " is not this run's: its first " +
                         std::to_string(record.metrics.bytes) +
                         " bytes differ from those the checkpoint recorded");
  // Rows after the checkpoint come again as the run trains those steps again.
  const double earlier = truncate_metrics(metrics, record.metrics.bytes);
  std::unique_ptr<FolderRun> run(
      new FolderRun(std::move(folder), std::move(trainer), run_json.run_id, run_json.schedule, earlier));
  if (record.flight) run->run_.restore_flight(*record.flight);
  // policy.h comes after the checkpoint: a crash between the two left the previous one.
  // It holds the checkpoint's own policy then, and is written again (the same bytes when
  // nothing was lost).
  if (record.policy_step == run->trainer_->step())
    save_policy_header(policy_header_info(*run->trainer_, run->run_.kept_policy(), run->run_.kept_step()),
                       run->folder_->file("policy.h").string());
  run->notes_ = std::move(notes);
  return run;
}

double FolderRun::seconds() const {
  return earlier_seconds_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

std::optional<EvaluationResult> FolderRun::advance(int64_t steps) {
  bool evaluation_due = false;
  try {
    evaluation_due = run_.train(steps);
  } catch (const TrainingDiverged& e) {
    throw RunFolderError(std::string(e.what()) + ". Stopped there; " + dir().string() +
                         " keeps its last checkpoint from before the divergence, if any");
  }
  const int64_t step = trainer_->step();
  std::optional<EvaluationResult> curve;
  if (evaluation_due) {
    curve = run_.evaluate(schedule_.eval_episodes, trainer_->seed() * 1000003u + static_cast<uint64_t>(step));
    std::optional<FlightCheckResult> check;
    if (run_.evaluated(*curve)) {
      check = run_.check_flight();
      run_.checked(*check, seconds());
    }
    metrics_.append(step, seconds(), *curve, trainer_->curriculum().weights(), check);
  }
  if (step % schedule_.checkpoint_interval == 0 || run_.finished()) save();
  return curve;
}

void FolderRun::save() {
  // The rows on disk before the checkpoint that fingerprints them.
  metrics_.sync();
  const RunRecord record{run_id_, fingerprint(folder_->file("metrics.csv")), run_.flight(), run_.kept_step()};
  save_checkpoint(*trainer_, folder_->file("checkpoint").string(), run_record_bytes(record));
  try {
    save_policy_header(policy_header_info(*trainer_, run_.kept_policy(), run_.kept_step()),
                       folder_->file("policy.h").string());
  } catch (const std::runtime_error& e) {
    throw RunFolderError(std::string(e.what()) + "; the checkpoint is saved: make room and continue with train --resume " +
                         dir().string() + ", which writes policy.h");
  }
}

std::string FolderRun::summary() const {
  char line[512];
  const auto& f = run_.flight();
  const int n = std::snprintf(line, sizeof line, "trained %lld steps in %.1f s", static_cast<long long>(trainer_->step()),
                              seconds());
  if (f)
    std::snprintf(line + n, sizeof line - n,
                  "; flew at step %lld after %.1f s (episode length %.1f, hover %.1f %% survive, %.3f m in xy)",
                  static_cast<long long>(f->step), f->seconds, f->check.episodes.length_mean,
                  100 * f->check.hover.survival, f->check.hover.position_error_xy_m);
  else if (run_.until_flying())
    std::snprintf(line + n, sizeof line - n,
                  "; did NOT fly within its budget of %lld steps (no evaluation met the flight bar); policy.h holds "
                  "the best policy its learning curve saw, from step %lld",
                  static_cast<long long>(trainer_->config().total_steps), static_cast<long long>(run_.kept_step()));
  else
    std::snprintf(line + n, sizeof line - n, "; did not fly in that time");
  return line;
}

}  // namespace rotorlab
