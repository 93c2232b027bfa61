#pragma once
// A `rotorlab train` folder belongs to one run:
//   - a lock (DIR/train.lock, a POSIX record lock as sweeps take) keeps a second train
//     out while one writes there;
//   - a new run starts only in a folder that holds none of a run's files, so a user's
//     policy.h or config.json is never overwritten;
//   - the run's identity (a random id in run.json and in every checkpoint; config.json
//     as the checkpoint's configuration; metrics.csv as its bytes up to the checkpoint,
//     fingerprinted in run.json) is checked before --resume writes anything;
//   - temporary files of atomic writes cut short by a crash (NAME.tmp.PID) are removed.
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/sweep/run_lock.hpp"
#include "core/rl/training_config.hpp"

namespace rotorlab::cli {

class RunFolder {
 public:
  // Creates the folder if needed and takes its lock; throws CommandError when another
  // process holds it or `dir` is not a folder.
  explicit RunFolder(const std::filesystem::path& dir);
  // Throws CommandError when the folder holds any file a run writes.
  void check_unused() const;
  // Throws CommandError when a run file is a link, device or folder (written atomically,
  // it would be replaced) or `required` ones are missing.
  void check_resumable() const;
  void remove_stale_temporaries() const;

 private:
  std::filesystem::path dir_;
  RunLock lock_;
};

std::string new_run_id();

// metrics.csv's length and a hash of its bytes, as run.json records them.
struct FileFingerprint {
  uint64_t bytes = 0, hash = 0;
};
FileFingerprint fingerprint(const std::filesystem::path& file);
// Whether `file` begins with the bytes `f` was taken of.
bool starts_with_fingerprint(const std::filesystem::path& file, const FileFingerprint& f);

// Throws CommandError when config.json does not hold `trained` (it was edited or replaced):
// --resume continues the run as it was trained, and must not leave a file that says otherwise.
void check_config_unchanged(const std::filesystem::path& config_file, const TrainingConfig& trained);

}  // namespace rotorlab::cli
