#pragma once
// A training run that lives in a run folder (run_folder.hpp): started or resumed there,
// trained in chunks by its driver (the train command, which adds flags and a progress
// display), evaluating, checking and saving on its schedule. Everything it writes goes
// through this file, in the order run_folder.hpp promises.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/rl/trainer.hpp"
#include "core/rl/training_run.hpp"
#include "core/run/run_folder.hpp"
#include "core/run/run_metrics.hpp"
#include "core/run/run_record.hpp"

namespace rotorlab {

class FolderRun {
 public:
  // A new run of `config` in `dir`. Throws RunFolderError when the folder is another
  // run's or a user's, the run would not fit in memory, or its policy could not be written
  // as a header at the end (the airframe's name, its control rate).
  static std::unique_ptr<FolderRun> start(const std::filesystem::path& dir, const TrainingConfig& config,
                                          const RunSchedule& schedule);
  // The run in `dir`, from its checkpoint, after checking that the folder's files are this
  // run's. Throws RunFolderError (CheckpointError for a damaged checkpoint).
  static std::unique_ptr<FolderRun> resume(const std::filesystem::path& dir);

  // Trains up to `steps` more steps (at least 1); when an evaluation falls due there, it
  // runs (with the flight check after a curve that passes the screen), its row goes to
  // metrics.csv and, on the checkpoint schedule or at the end, the folder is saved. The
  // evaluation is returned when one ran. Throws RunFolderError when training diverges
  // (nothing of it is saved) or a file cannot be written.
  std::optional<EvaluationResult> advance(int64_t steps);
  bool finished() const { return run_.finished(); }
  // Checkpoint, then policy.h (Ctrl-C saves this way too).
  void save();

  const Trainer& trainer() const { return *trainer_; }
  const TrainingRun& run() const { return run_; }
  const std::filesystem::path& dir() const { return folder_->dir(); }
  // The run's wall-clock seconds, earlier sessions of a resumed run included.
  double seconds() const;
  // What the folder needed before the run began (stale temporaries removed, a stopped
  // start replaced), for the driver to tell the user.
  const std::vector<std::string>& notes() const { return notes_; }
  // The run's last line: how long it trained, and when (or whether) it flew.
  std::string summary() const;

 private:
  FolderRun(std::unique_ptr<RunFolder> folder, std::unique_ptr<Trainer> trainer, std::string run_id,
            RunSchedule schedule, double earlier_seconds);
  std::unique_ptr<RunFolder> folder_;
  std::unique_ptr<Trainer> trainer_;
  std::string run_id_;
  RunSchedule schedule_;
  TrainingRun run_;
  MetricsWriter metrics_;
  double earlier_seconds_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::vector<std::string> notes_;
};

}  // namespace rotorlab
