#include "core/sweep/run_files.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/util/atomic_file.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path sweep_file(const fs::path& sweep_dir) { return sweep_dir / "sweep.json"; }

void init_sweep_dir(const fs::path& sweep_dir, const SweepDefinition& sweep) {
  const json wanted = sweep_to_json(sweep);
  if (fs::exists(sweep_file(sweep_dir))) {
    const json held = sweep_to_json(load_sweep_dir(sweep_dir));
    if (held == wanted) return;
    std::string differences;
    for (const auto& item : wanted.items())
      if (!held.contains(item.key()) || held[item.key()] != item.value())
        differences += (differences.empty() ? "" : ", ") + item.key();
    throw SweepError(sweep_dir.string() + " already holds a different sweep (it differs in: " + differences +
                     "); run this sweep into another folder, or run the one it holds (" + sweep_file(sweep_dir).string() +
                     ")");
  }
  fs::create_directories(sweep_dir);
  write_file_atomically(sweep_file(sweep_dir).string(), wanted.dump(2) + "\n");
}

SweepDefinition load_sweep_dir(const fs::path& sweep_dir) {
  if (!fs::exists(sweep_file(sweep_dir)))
    throw SweepError(sweep_dir.string() + " holds no sweep (no sweep.json); start one with rotorlab sweep run FILE --out " +
                     sweep_dir.string());
  return load_sweep_file(sweep_file(sweep_dir).string());
}

fs::path evaluation_overrides_file(const fs::path& sweep_dir) { return sweep_dir / "evaluation_overrides.json"; }

fs::path configuration_file(const fs::path& sweep_dir, const SweepConfiguration& c) {
  return sweep_dir / "runs" / c.name / "training_config.json";
}

std::string run_name(const SweepDefinition& sweep, size_t run) {
  return sweep.configuration_of(run).name + "/seed_" + std::to_string(sweep.seed_of(run));
}

RunFiles run_files(const fs::path& sweep_dir, const SweepDefinition& sweep, size_t run) {
  RunFiles f;
  const std::string seed = "seed_" + std::to_string(sweep.seed_of(run));
  f.dir = sweep_dir / "runs" / sweep.configuration_of(run).name / seed;
  f.result = f.dir / "result.json";
  f.failure = f.dir / "failure.json";
  f.lock = f.dir / "lock";
  f.metrics = f.dir / "metrics.csv";
  f.checkpoint = f.dir / "checkpoint";
  f.log = sweep_dir / "logs" / (sweep.configuration_of(run).name + "-" + seed + ".log");
  return f;
}

namespace {

// JSON has no infinity: null says "no survivor to measure".
json finite_or_null(double x) { return std::isfinite(x) ? json(x) : json(); }

std::optional<json> read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return parse_json(in);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

}  // namespace

void write_result(const fs::path& path, const RunResult& r) {
  const json j = {{"steps", r.steps},
                  {"hover_episodes", r.hover_episodes},
                  {"hover_seed", r.hover_seed},
                  {"hover_survival", r.hover_survival},
                  {"hover_position_error_m", finite_or_null(r.hover_position_error_m)},
                  {"hover_position_error_xy_m", finite_or_null(r.hover_position_error_xy_m)}};
  write_file_atomically(path.string(), j.dump(2) + "\n");
}

std::optional<RunResult> read_result(const fs::path& path, std::string* problem) {
  const auto invalid = [&](const std::string& why) -> std::optional<RunResult> {
    if (problem) *problem = path.string() + " " + why;
    return std::nullopt;
  };
  std::error_code error;
  if (!fs::exists(path, error)) return std::nullopt;
  const auto j = read_json(path);
  if (!j) return invalid("is not valid JSON");
  try {
    RunResult r;
    r.steps = j->at("steps").get<int64_t>();
    r.hover_episodes = j->at("hover_episodes").get<int>();
    r.hover_seed = j->at("hover_seed").get<uint64_t>();
    r.hover_survival = j->at("hover_survival").get<double>();
    const json& e = j->at("hover_position_error_m");
    r.hover_position_error_m = e.is_null() ? INFINITY : e.get<double>();
    // Optional, so that the runs of a sweep started by an older rotorlab stay complete.
    const auto xy = j->find("hover_position_error_xy_m");
    r.hover_position_error_xy_m = xy == j->end() ? NAN : xy->is_null() ? INFINITY : xy->get<double>();
    // Only what a run can produce; anything else was edited or damaged.
    if (r.steps <= 0 || r.hover_episodes <= 0) return invalid("has non-positive steps or hover_episodes");
    if (!(r.hover_survival >= 0 && r.hover_survival <= 1))
      return invalid("has hover_survival " + j->at("hover_survival").dump() + ", outside [0, 1]");
    if (!(r.hover_position_error_m >= 0) || r.hover_position_error_xy_m < 0)
      return invalid("has a negative hover position error");
    return r;
  } catch (const json::exception& e) {
    return invalid(std::string("lacks a field or has one of the wrong type: ") + e.what());
  }
}

void write_failure(const fs::path& path, const RunFailure& f) {
  write_file_atomically(path.string(), json{{"interrupted", f.interrupted}, {"reason", f.reason}}.dump(2) + "\n");
}

std::optional<RunFailure> read_failure(const fs::path& path) {
  const auto j = read_json(path);
  if (!j) return std::nullopt;
  return RunFailure{j->value("interrupted", false), j->value("reason", std::string("unknown"))};
}

}  // namespace rotorlab
