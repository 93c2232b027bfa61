#pragma once
// One process at a time runs a given (configuration, seed): the local runner, a Slurm
// task, or a second sweep started by mistake must not train into the same directory.
// POSIX record locks (fcntl) are used because they can be tested without being taken
// (the status display must not steal a lock from a task that is just starting), work on
// NFS, and vanish with the process that held them, however it died.
#include <filesystem>

namespace rotorlab {

class RunLock {
 public:
  // Takes the lock on `path` (created if missing); false when another process holds it.
  bool try_acquire(const std::filesystem::path& path);
  ~RunLock();

  // Whether some process holds the lock on `path` now.
  static bool held(const std::filesystem::path& path);

 private:
  int fd_ = -1;
};

}  // namespace rotorlab
