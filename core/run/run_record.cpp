#include "core/run/run_record.hpp"

#include <fstream>

#include "core/util/atomic_file.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {

namespace fs = std::filesystem;
using nlohmann::json;

void write_run_json(const fs::path& path, const std::string& run_id, const RunSchedule& s) {
  const json j = {{"run_id", run_id},
                  {"eval_interval", s.eval_interval},
                  {"eval_episodes", s.eval_episodes},
                  {"eval_overrides", s.eval_overrides},
                  {"checkpoint_interval", s.checkpoint_interval},
                  {"until_flying", s.until_flying}};
  write_file_atomically(path.string(), j.dump(2) + "\n");
}

RunJson read_run_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw RunFolderError(path.string() + " is missing");
  RunJson r;
  RunSchedule& s = r.schedule;
  try {
    const json j = parse_json(in);
    s.eval_interval = j.at("eval_interval").get<int64_t>();
    s.eval_episodes = j.at("eval_episodes").get<int>();
    s.checkpoint_interval = j.at("checkpoint_interval").get<int64_t>();
    // Absent in older runs: no overrides, no identity, and they trained their steps.
    s.eval_overrides = j.value("eval_overrides", json::object());
    s.until_flying = j.value("until_flying", false);
    r.run_id = j.value("run_id", std::string());
    r.metrics = {j.value("metrics_bytes", uint64_t{0}), j.value("metrics_hash", uint64_t{0})};
    if (j.contains("flew")) r.flight = flight_record_from_json(j.at("flew"));
  } catch (const json::exception& e) {
    throw RunFolderError(path.string() + " is damaged: " + e.what());
  }
  if (s.eval_interval <= 0 || s.eval_episodes <= 0 || s.checkpoint_interval <= 0)
    throw RunFolderError(path.string() + " has non-positive intervals");
  return r;
}

std::string run_record_bytes(const RunRecord& r) {
  json j = {{"run_id", r.run_id},
            {"metrics_bytes", r.metrics.bytes},
            {"metrics_hash", r.metrics.hash},
            {"policy_step", r.policy_step}};
  if (r.flight) j["flew"] = flight_record_to_json(*r.flight);
  return j.dump();
}

RunRecord read_run_record(const std::string& bytes, const RunJson& run_json) {
  if (bytes.empty() || bytes[0] != '{') return {bytes, run_json.metrics, run_json.flight, -1};
  try {
    const json j = parse_json(bytes);
    RunRecord r;
    r.run_id = j.at("run_id").get<std::string>();
    r.metrics = {j.at("metrics_bytes").get<uint64_t>(), j.at("metrics_hash").get<uint64_t>()};
    r.policy_step = j.at("policy_step").get<int64_t>();
    if (j.contains("flew")) r.flight = flight_record_from_json(j.at("flew"));
    return r;
  } catch (const std::exception& e) {
    throw RunFolderError(std::string("the checkpoint's run record is damaged: ") + e.what());
  }
}

std::optional<FlightRecord> recorded_flight(const std::string& record_bytes, const fs::path& run_json) {
  try {
    const bool legacy = record_bytes.empty() || record_bytes[0] != '{';
    return read_run_record(record_bytes, legacy && fs::is_regular_file(run_json) ? read_run_json(run_json) : RunJson{}).flight;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace rotorlab
