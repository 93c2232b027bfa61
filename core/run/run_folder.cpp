#include "core/run/run_folder.hpp"

#include <cstdio>
#include <fstream>
#include <random>
#include <vector>

#include "core/run/run_record.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {

namespace fs = std::filesystem;

namespace {

constexpr uint64_t kFnvOffset = 1469598103934665603ull, kFnvPrime = 1099511628211ull;

uint64_t fnv1a(uint64_t hash, const char* data, size_t n) {
  for (size_t i = 0; i < n; ++i) hash = (hash ^ static_cast<unsigned char>(data[i])) * kFnvPrime;
  return hash;
}

}  // namespace

RunFolder::RunFolder(const fs::path& dir) : dir_(dir) {
  std::error_code error;
  if (fs::exists(dir_, error) && !fs::is_directory(dir_, error))
    throw RunFolderError(dir_.string() + " exists and is not a folder; a run needs a folder of its own");
  fs::create_directories(dir_);
  if (!lock_.try_acquire(dir_ / "train.lock"))
    throw RunFolderError(dir_.string() + " is in use: another rotorlab train is writing into it (it holds " +
                       (dir_ / "train.lock").string() + "); wait for it to end or choose another folder");
}

bool RunFolder::clear_for_new_run() const {
  std::error_code error;
  if (fs::symlink_status(file("checkpoint"), error).type() != fs::file_type::not_found)
    throw RunFolderError(dir_.string() + " already holds a run; continue it with --resume " + dir_.string() +
                         " or choose another --out");
  // A start stopped before its first checkpoint: run.json (written first) is valid, and no
  // policy.h (written after checkpoints only) can be a user's. Its files are the run's own.
  bool stopped_start = false;
  if (fs::is_regular_file(fs::symlink_status(file("run.json"), error)) &&
      !fs::exists(fs::symlink_status(file("policy.h"), error))) {
    try {
      read_run_json(file("run.json"));
      stopped_start = true;
    } catch (const RunFolderError&) {
    }
  }
  std::string present;
  for (const char* name : kTrainRunFiles) {
    const fs::file_status status = fs::symlink_status(file(name), error);
    if (status.type() == fs::file_type::not_found) continue;
    if (stopped_start && fs::is_regular_file(status)) continue;
    present += (present.empty() ? "" : ", ") + std::string(name);
  }
  if (!present.empty())
    throw RunFolderError(dir_.string() + " already holds " + present +
                         ", which a new run would overwrite; choose another --out, or move those files away");
  if (stopped_start)
    for (const char* name : kTrainRunFiles) fs::remove(file(name));
  return stopped_start;
}

void RunFolder::check_resumable() const {
  for (const char* name : kTrainRunFiles) {
    const fs::path path = dir_ / name;
    std::error_code error;
    const fs::file_status status = fs::symlink_status(path, error);
    const bool optional = std::string(name) == "policy.h";
    if (status.type() == fs::file_type::not_found) {
      if (optional) continue;
      throw RunFolderError("cannot resume: " + path.string() + " is missing; the folder does not hold a whole run");
    }
    if (!fs::is_regular_file(status))
      throw RunFolderError("cannot resume: " + path.string() +
                         " is not a regular file (a link, device or folder), which the run would replace");
  }
}

std::vector<fs::path> RunFolder::remove_stale_temporaries() const {
  // Under the lock no other train writes here, so every NAME.tmp.* of a run file is
  // what a process killed inside an atomic write left behind.
  std::vector<fs::path> stale;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir_)) {
    const std::string name = entry.path().filename().string();
    for (const char* output : kTrainRunFiles)
      if (name.rfind(std::string(output) + ".tmp.", 0) == 0) stale.push_back(entry.path());
  }
  for (const fs::path& path : stale) fs::remove(path);
  return stale;
}

std::string new_run_id() {
  // From the system's entropy, not the run's generators: training stays a function of its seed.
  std::random_device entropy;
  char id[33];
  for (int i = 0; i < 4; ++i) std::snprintf(id + 8 * i, 9, "%08x", static_cast<unsigned>(entropy()));
  return id;
}

FileFingerprint fingerprint(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  FileFingerprint f{0, kFnvOffset};
  char buffer[4096];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    f.hash = fnv1a(f.hash, buffer, static_cast<size_t>(in.gcount()));
    f.bytes += static_cast<uint64_t>(in.gcount());
  }
  if (in.bad()) throw RunFolderError("cannot read " + file.string());
  return f;
}

bool starts_with_fingerprint(const fs::path& file, const FileFingerprint& f) {
  std::ifstream in(file, std::ios::binary);
  uint64_t hash = kFnvOffset, left = f.bytes;
  char buffer[4096];
  while (left > 0 && in.read(buffer, static_cast<std::streamsize>(std::min<uint64_t>(left, sizeof buffer)))) {
    hash = fnv1a(hash, buffer, static_cast<size_t>(in.gcount()));
    left -= static_cast<uint64_t>(in.gcount());
  }
  return left == 0 && hash == f.hash;
}

void check_config_unchanged(const fs::path& config_file, const TrainingConfig& trained) {
  const nlohmann::json expected = training_config_to_json(trained);
  const std::string refuse = "cannot resume: " + config_file.string();
  const std::string advice =
      "; --resume continues the run as it was trained: restore the file, or start a new run with --config";
  nlohmann::json held;
  try {
    std::ifstream in(config_file);
    held = training_config_to_json(saved_training_config_from_json(parse_json(in)));
  } catch (const std::exception& e) {
    throw RunFolderError(refuse + " no longer holds this run's configuration (" + e.what() + ")" + advice);
  }
  if (held == expected) return;
  const nlohmann::json difference = nlohmann::json::diff(expected, held);
  const std::string where = difference.empty() ? "" : difference[0].value("path", "");
  const nlohmann::json::json_pointer pointer(where);
  const std::string was = expected.contains(pointer) ? expected[pointer].dump() : "absent";
  const std::string now = held.contains(pointer) ? held[pointer].dump() : "absent";
  throw RunFolderError(refuse + " differs from the run's checkpoint: " + where + " is " + now + " in the file but " + was +
                     " in the checkpoint" + advice);
}

}  // namespace rotorlab
