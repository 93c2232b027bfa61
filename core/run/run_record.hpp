#pragma once
// What a run folder records about its run beside the trainer's state:
//   run.json, written once as the run starts (it marks the folder as a run's): the run's
//     id and schedule;
//   the run record, carried inside every checkpoint (its run-identity bytes): the run's
//     id, metrics.csv's fingerprint as of the checkpoint, when the run first flew, and the
//     step whose policy policy.h holds.
// The record travels with the state it describes, in the one atomic write of the
// checkpoint, so no crash can leave the two apart. Runs from before it kept the
// fingerprint and the flight in run.json, rewritten after each checkpoint; they resume.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/rl/training_run.hpp"
#include "core/run/run_folder.hpp"

namespace rotorlab {

// How the train command evaluates and checkpoints, so a resumed run writes the same rows.
struct RunSchedule {
  int64_t eval_interval = kDefaultEvaluationInterval;
  // 256: a curve of 32 episodes, though cheaper, misses the flight screen more often
  // (docs/results.md, "Time to a flying policy"), so runs fly no sooner.
  int eval_episodes = 256;
  nlohmann::json eval_overrides = nlohmann::json::object();  // of the MDP/model evaluations fly under
  int64_t checkpoint_interval = 100000;
  // Stops at the first check that flies (train without --steps); else trains its budget.
  bool until_flying = true;
};

struct RunJson {
  std::string run_id;  // empty in runs from before identities
  RunSchedule schedule;
  // What runs from before the checkpoint's record kept here.
  FileFingerprint metrics;
  std::optional<FlightRecord> flight;
};
void write_run_json(const std::filesystem::path& path, const std::string& run_id, const RunSchedule& schedule);
// Throws RunFolderError naming the file and what is wrong with it.
RunJson read_run_json(const std::filesystem::path& path);

struct RunRecord {
  std::string run_id;
  FileFingerprint metrics;
  std::optional<FlightRecord> flight;
  int64_t policy_step = -1;  // -1: unknown (runs from before the record)
};
std::string run_record_bytes(const RunRecord& record);
// The record a checkpoint carries; from a checkpoint older than records (its bytes a bare
// run id, maybe empty), that id with the rest from the run's run.json. Throws
// RunFolderError for a record that does not parse.
RunRecord read_run_record(const std::string& bytes, const RunJson& run_json);
// When a checkpoint's run first flew, from its record (or, for older checkpoints, the
// run.json beside it); empty when it has not flown, or neither says (the checkpoint is
// what eval flies; a damaged note only loses the note).
std::optional<FlightRecord> recorded_flight(const std::string& record_bytes, const std::filesystem::path& run_json);

}  // namespace rotorlab
