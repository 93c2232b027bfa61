#include "core/sweep/sweep_definition.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include "core/rl/evaluation.hpp"
#include "core/util/json_source_lines.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {
namespace {

using nlohmann::json;

// Reads the parsed file field by field; every complaint names the line it is about.
class Reader {
 public:
  Reader(const std::string& text, const std::string& source) : lines_(text), source_(source) {}

  [[noreturn]] void fail(const std::string& pointer, const std::string& reason) const {
    throw SweepError(source_ + ":" + std::to_string(lines_.line(pointer)) + ": " + reason);
  }

  void check_known(const json& object, const std::string& pointer, const std::set<std::string>& known) const {
    if (!object.is_object()) fail(pointer, where(pointer) + " must be an object, got " + object.dump());
    for (const auto& item : object.items())
      if (!known.count(item.key())) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(json_pointer_child(pointer, item.key()), "unknown field \"" + item.key() + "\" (known: " + list + ")");
      }
  }

  // A positive integer up to `limit`, checked before anything is sized by it.
  int64_t integer(const json& object, const std::string& pointer, const char* key, int64_t fallback, int64_t limit) const {
    if (!object.contains(key)) return fallback;
    const json& v = object[key];
    const std::string p = json_pointer_child(pointer, key);
    if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(limit)) || v.get<int64_t>() <= 0 ||
        v.get<int64_t>() > limit)
      fail(p, where(p) + " must be a positive integer up to " + std::to_string(limit) + ", got " + v.dump());
    return v.get<int64_t>();
  }

  uint64_t seed(const json& v, const std::string& pointer) const {
    if (!v.is_number_unsigned()) fail(pointer, where(pointer) + " must be a non-negative integer, got " + v.dump());
    return v.get<uint64_t>();
  }

  std::string string(const json& object, const std::string& pointer, const char* key, const std::string& fallback) const {
    if (!object.contains(key)) return fallback;
    const std::string p = json_pointer_child(pointer, key);
    if (!object[key].is_string()) fail(p, where(p) + " must be a string, got " + object[key].dump());
    return object[key].get<std::string>();
  }

  // "/configurations/2/overrides" -> "configurations[2].overrides", as users read it.
  static std::string where(const std::string& pointer) {
    std::string out;
    std::istringstream tokens(pointer.empty() ? "" : pointer.substr(1));  // "" is the whole file
    std::string token;
    while (std::getline(tokens, token, '/')) {
      if (!token.empty() && token.find_first_not_of("0123456789") == std::string::npos) out += "[" + token + "]";
      else out += (out.empty() ? "" : ".") + token;
    }
    return out.empty() ? "the sweep" : out;
  }

  // The pointer of a TrainingConfig field ("td3.batch_size") inside `pointer`.
  static std::string field_pointer(const std::string& pointer, const std::string& dotted) {
    std::string out = pointer;
    std::istringstream parts(dotted);
    std::string part;
    while (std::getline(parts, part, '.')) out = json_pointer_child(out, part);
    return out;
  }

 private:
  JsonSourceLines lines_;
  std::string source_;
};

bool valid_name(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (const char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') return false;
  return true;
}

std::vector<uint64_t> read_seeds(const Reader& r, const json& j) {
  if (!j.contains("seeds")) r.fail("", "\"seeds\" is missing: a list [1, 2, ...] or {\"first\": 1, \"count\": 10}");
  const json& s = j["seeds"];
  std::vector<uint64_t> seeds;
  if (s.is_array()) {
    if (s.size() > size_t(kMaxSweepRuns))
      r.fail("/seeds", "a sweep has at most " + std::to_string(kMaxSweepRuns) + " runs; " + std::to_string(s.size()) + " seeds are listed");
    std::set<uint64_t> seen;
    for (size_t i = 0; i < s.size(); ++i) {
      const std::string p = "/seeds/" + std::to_string(i);
      seeds.push_back(r.seed(s[i], p));
      if (!seen.insert(seeds.back()).second) r.fail(p, "seed " + std::to_string(seeds.back()) + " is listed twice");
    }
  } else if (s.is_object()) {
    r.check_known(s, "/seeds", {"first", "count"});
    const uint64_t first = s.contains("first") ? r.seed(s["first"], "/seeds/first") : 1;
    const int64_t count = r.integer(s, "/seeds", "count", 0, kMaxSweepRuns);
    if (count == 0) r.fail("/seeds", "seeds.count is missing");
    if (first > UINT64_MAX - uint64_t(count - 1)) r.fail("/seeds/first", "seeds.first + seeds.count - 1 is beyond 2^64 - 1");
    for (int64_t i = 0; i < count; ++i) seeds.push_back(first + static_cast<uint64_t>(i));
  } else {
    r.fail("/seeds", "seeds must be a list [1, 2, ...] or {\"first\": 1, \"count\": 10}, got " + s.dump());
  }
  if (seeds.empty()) r.fail("/seeds", "seeds must not be empty");
  return seeds;
}

std::vector<int64_t> read_checkpoints(const Reader& r, const json& j, const SweepDefinition& sweep) {
  if (!j.contains("checkpoints")) return {sweep.steps};
  const json& c = j["checkpoints"];
  if (!c.is_array() || c.empty()) r.fail("/checkpoints", "checkpoints must be a non-empty list of steps, got " + c.dump());
  std::vector<int64_t> out;
  for (size_t i = 0; i < c.size(); ++i) {
    const std::string p = "/checkpoints/" + std::to_string(i);
    if (!c[i].is_number_integer() || c[i].get<int64_t>() <= 0) r.fail(p, "a checkpoint must be a positive step count, got " + c[i].dump());
    const int64_t step = c[i].get<int64_t>();
    if (step > sweep.steps)
      r.fail(p, "checkpoint " + std::to_string(step) + " is after the end of training (steps " + std::to_string(sweep.steps) + ")");
    // A run is evaluated every eval_interval steps and at its last step; a checkpoint
    // must be one of those evaluations.
    if (step % sweep.eval_interval != 0 && step != sweep.steps)
      r.fail(p, "checkpoint " + std::to_string(step) + " is not a multiple of eval_interval " +
                    std::to_string(sweep.eval_interval) + ", so no evaluation happens there");
    if (!out.empty() && step <= out.back()) r.fail(p, "checkpoints must be increasing");
    out.push_back(step);
  }
  return out;
}

// The configuration's TrainingConfig: defaults, then the base, then its overrides; a bad
// field is reported on the line of the overrides (or the base) that set it.
TrainingConfig resolve(const Reader& r, const SweepDefinition& sweep, const json& overrides, const std::string& pointer,
                       const std::string& name) {
  for (const auto& [where, object] : {std::pair<std::string, const json*>{pointer, &overrides}, {"/base", &sweep.base}}) {
    if (object->contains("seed")) r.fail(json_pointer_child(where, "seed"), "\"seed\" is set per run from the sweep's seeds");
    if (object->contains("total_steps")) r.fail(json_pointer_child(where, "total_steps"), "\"total_steps\" is set by the sweep's \"steps\"");
    // The earlier layout's place of it.
    if (object->contains("td3") && (*object)["td3"].is_object() && (*object)["td3"].contains("total_steps"))
      r.fail(where + "/td3/total_steps", "\"td3.total_steps\" is set by the sweep's \"steps\"");
  }
  json merged = sweep.base;
  merged.merge_patch(overrides);
  if (merged.is_object()) merged["total_steps"] = sweep.steps;
  try {
    return training_config_from_json(merged);
  } catch (const ConfigError& e) {
    std::string at = pointer;
    if (!e.field.empty()) {
      // Point at the line that set the field: the overrides, else the base.
      const json::json_pointer in_overrides(Reader::field_pointer("", e.field));
      at = overrides.contains(in_overrides) ? Reader::field_pointer(pointer, e.field)
           : sweep.base.contains(in_overrides) ? Reader::field_pointer("/base", e.field)
                                               : pointer;
    }
    r.fail(at, "configuration \"" + name + "\": " + e.what());
  }
}

void read_configurations(const Reader& r, const json& j, SweepDefinition& sweep) {
  if (!j.contains("configurations")) r.fail("", "\"configurations\" is missing");
  const json& list = j["configurations"];
  if (!list.is_array() || list.empty()) r.fail("/configurations", "configurations must be a non-empty list, got " + list.dump());
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string p = "/configurations/" + std::to_string(i);
    const json& c = list[i];
    r.check_known(c, p, {"name", "label", "overrides"});
    SweepConfiguration out;
    out.name = r.string(c, p, "name", "");
    if (!valid_name(out.name))
      r.fail(c.contains("name") ? p + "/name" : p,
             "configuration names are directory names: letters, digits, '_', '-' and '.', not starting with '.'; got \"" +
                 out.name + "\"");
    if (!names.insert(out.name).second) r.fail(p + "/name", "configuration \"" + out.name + "\" is defined twice");
    out.label = r.string(c, p, "label", out.name);
    out.overrides = c.contains("overrides") ? c["overrides"] : json::object();
    if (!out.overrides.is_object()) r.fail(p + "/overrides", "overrides must be an object, got " + out.overrides.dump());
    out.config = resolve(r, sweep, out.overrides, p + "/overrides", out.name);
    try {
      evaluation_setting(out.config, sweep.evaluation_overrides);
    } catch (const ConfigError& e) {
      r.fail(e.field.empty() ? "/evaluation_overrides" : Reader::field_pointer("/evaluation_overrides", e.field),
             "evaluation_overrides for configuration \"" + out.name + "\": " + e.what());
    }
    sweep.configurations.push_back(std::move(out));
  }
}

}  // namespace

SweepDefinition parse_sweep(const std::string& text, const std::string& source) {
  json j;
  try {
    j = parse_json(text);
  } catch (const json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line L, column C: why".
    std::string why = e.what();
    const size_t colon = why.find(": ");
    if (colon != std::string::npos) why = why.substr(colon + 2);
    throw SweepError(source + ":" + std::to_string(line_of_offset(text, e.byte == 0 ? 0 : e.byte - 1)) +
                     ": not valid JSON: " + why);
  }
  const Reader r(text, source);
  r.check_known(j, "", {"description", "steps", "seeds", "checkpoints", "eval_interval", "eval_episodes",
                        "hover_episodes", "checkpoint_interval", "keep_checkpoints", "base", "evaluation_overrides",
                        "configurations"});
  SweepDefinition sweep;
  sweep.description = r.string(j, "", "description", "");
  if (!j.contains("steps")) r.fail("", "\"steps\" is missing: the training steps of every run");
  sweep.steps = r.integer(j, "", "steps", 0, kMaxTotalSteps);
  sweep.seeds = read_seeds(r, j);
  sweep.eval_interval = r.integer(j, "", "eval_interval", sweep.eval_interval, kMaxTotalSteps);
  sweep.eval_episodes = static_cast<int>(r.integer(j, "", "eval_episodes", sweep.eval_episodes, kMaxEvaluationEpisodes));
  sweep.hover_episodes = static_cast<int>(r.integer(j, "", "hover_episodes", sweep.hover_episodes, kMaxEvaluationEpisodes));
  sweep.checkpoint_interval = r.integer(j, "", "checkpoint_interval", sweep.checkpoint_interval, kMaxTotalSteps);
  sweep.checkpoints = read_checkpoints(r, j, sweep);
  if (j.contains("keep_checkpoints")) {
    if (!j["keep_checkpoints"].is_boolean()) r.fail("/keep_checkpoints", "keep_checkpoints must be true or false, got " + j["keep_checkpoints"].dump());
    sweep.keep_checkpoints = j["keep_checkpoints"].get<bool>();
  }
  if (j.contains("base")) {
    sweep.base = j["base"];
    if (!sweep.base.is_object()) r.fail("/base", "base must be an object of training overrides, got " + sweep.base.dump());
  }
  if (j.contains("evaluation_overrides")) sweep.evaluation_overrides = j["evaluation_overrides"];
  if (j.contains("configurations") && j["configurations"].is_array() &&
      j["configurations"].size() * sweep.seeds.size() > size_t(kMaxSweepRuns))
    r.fail("/configurations", "a sweep has at most " + std::to_string(kMaxSweepRuns) + " runs (configurations x seeds), this one " +
                                  std::to_string(j["configurations"].size() * sweep.seeds.size()));
  read_configurations(r, j, sweep);
  return sweep;
}

SweepDefinition load_sweep_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SweepError("cannot open sweep file " + path);
  return parse_sweep(read_at_most(in), path);  // parse_json refuses a text over the limit
}

json sweep_to_json(const SweepDefinition& s) {
  json configurations = json::array();
  for (const auto& c : s.configurations)
    configurations.push_back({{"name", c.name}, {"label", c.label}, {"overrides", c.overrides}});
  return {{"description", s.description},
          {"steps", s.steps},
          {"seeds", s.seeds},
          {"checkpoints", s.checkpoints},
          {"eval_interval", s.eval_interval},
          {"eval_episodes", s.eval_episodes},
          {"hover_episodes", s.hover_episodes},
          {"checkpoint_interval", s.checkpoint_interval},
          {"keep_checkpoints", s.keep_checkpoints},
          {"base", s.base},
          {"evaluation_overrides", s.evaluation_overrides},
          {"configurations", configurations}};
}

}  // namespace rotorlab
