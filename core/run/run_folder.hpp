#pragma once
// A `rotorlab train` folder, one run's files (the train command writes them, sweeps and
// tests read them):
//   run.json     written first, once: the run's id and schedule (run_record.hpp); a folder
//                holding it belongs to a run
//   config.json  the full configuration (model, MDP, TD3, seed)
//   metrics.csv  one row per evaluation (run_metrics.hpp)
//   checkpoint   the resumable state, with the run record (run_record.hpp)
//   policy.h     the kept policy as a firmware-ready C header, rewritten after each checkpoint
//   train.lock   held while a train writes here
// Every file is written atomically or appended to, in an order where a crash at any point
// leaves a folder that `train --resume` continues (there is a checkpoint) or that a new
// `train --out` into it starts again (there is none yet): the checkpoint is the commit
// point, and what else the folder holds either came before it (run.json, config.json, the
// rows it fingerprints) or is rebuilt from it (policy.h, rows after it).
// This module's checks, before anything is written:
//   - the lock keeps a second train out while one writes here;
//   - a new run starts only in a folder holding none of a run's files, or the files of a
//     start that never reached its first checkpoint; a user's policy.h or config.json is
//     never overwritten;
//   - --resume checks that the checkpoint, config.json and metrics.csv are this run's;
//   - temporaries of atomic writes cut short by a crash (NAME.tmp.PID) are removed.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/rl/training_config.hpp"
#include "core/run/run_lock.hpp"

namespace rotorlab {

// A folder that cannot hold the run asked of it, or run files that do not belong together.
struct RunFolderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The files `rotorlab train` writes into its folder; nothing else in a run folder is train's.
inline const char* const kTrainRunFiles[] = {"config.json", "run.json", "metrics.csv", "checkpoint", "policy.h"};

class RunFolder {
 public:
  // Creates the folder if needed and takes its lock; throws RunFolderError when another
  // process holds it or `dir` is not a folder.
  explicit RunFolder(const std::filesystem::path& dir);
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path file(const char* name) const { return dir_ / name; }

  // For a new run: throws RunFolderError when the folder holds a checkpoint (a run to
  // resume) or any run file that is not a stopped start's. A stopped start (a valid
  // run.json, no checkpoint and no policy.h) is replaced: its files are removed, and the
  // return value says so.
  bool clear_for_new_run() const;
  // For --resume: throws RunFolderError when a run file is a link, device or folder (written
  // atomically, it would be replaced) or one the run needs is missing.
  void check_resumable() const;
  // The stale temporaries removed.
  std::vector<std::filesystem::path> remove_stale_temporaries() const;

 private:
  std::filesystem::path dir_;
  RunLock lock_;
};

std::string new_run_id();

// A file's length and a hash of its bytes, as the run record keeps metrics.csv's.
struct FileFingerprint {
  uint64_t bytes = 0, hash = 0;
};
FileFingerprint fingerprint(const std::filesystem::path& file);
// Whether `file` begins with the bytes `f` was taken of.
bool starts_with_fingerprint(const std::filesystem::path& file, const FileFingerprint& f);

// Throws RunFolderError when config.json does not hold `trained` (it was edited or
// replaced): --resume continues the run as it was trained, and must not leave a file that
// says otherwise.
void check_config_unchanged(const std::filesystem::path& config_file, const TrainingConfig& trained);

}  // namespace rotorlab
