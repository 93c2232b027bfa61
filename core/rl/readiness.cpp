#include "core/rl/readiness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "core/control/policy_controller.hpp"
#include "core/control/tracking.hpp"
#include "core/control/trajectory.hpp"
#include "core/mdp/mdp_config_json.hpp"
#include "core/mdp/position_integral.hpp"
#include "core/sim/quadrotor_model_json.hpp"
#include "core/util/json_limits.hpp"

namespace rotorlab {

// configs/readiness.json as text (readiness_suite_file.cpp in the build folder).
extern const char kReadinessSuiteText[];

namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw ConfigError("readiness field \"" + field + "\": " + what, field);
}

void only_known(const json& j, const std::string& where, const std::set<std::string>& known) {
  if (!j.is_object()) bad(where, "must be an object, got " + j.dump());
  for (const auto& item : j.items())
    if (!known.count(item.key())) bad(where.empty() ? item.key() : where + "." + item.key(), "unknown field");
}

double number_in(const json& j, const std::string& field, double lo, double hi) {
  if (!j.is_number()) bad(field, "must be a number, got " + j.dump());
  const double x = j.get<double>();
  if (!(x >= lo && x <= hi)) bad(field, "must be from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " + j.dump());
  return x;
}

// Multiplies every number in `j` by `factor`; how many there were.
int scale_numbers(json& j, double factor) {
  if (j.is_number()) {
    j = j.get<double>() * factor;
    return 1;
  }
  int n = 0;
  if (j.is_array() || j.is_object())
    for (auto& item : j) n += scale_numbers(item, factor);
  return n;
}

}  // namespace

ReadinessSuite readiness_suite_from_json(const json& j) {
  only_known(j, "", {"about", "rule", "conditions", "figure_eight_periods_s"});
  ReadinessSuite suite;
  if (j.contains("rule")) {
    const json& r = j["rule"];
    only_known(r, "rule", {"min_hover_survival", "max_hover_error_xy_m"});
    if (r.contains("min_hover_survival"))
      suite.rule.min_hover_survival = number_in(r["min_hover_survival"], "rule.min_hover_survival", 0, 1);
    if (r.contains("max_hover_error_xy_m"))
      suite.rule.max_hover_error_xy_m = number_in(r["max_hover_error_xy_m"], "rule.max_hover_error_xy_m", 0, 10);
  }
  if (j.contains("figure_eight_periods_s")) {
    const json& periods = j["figure_eight_periods_s"];
    if (!periods.is_array()) bad("figure_eight_periods_s", "must be a list of periods in s, got " + periods.dump());
    for (size_t i = 0; i < periods.size(); ++i)
      suite.figure_eight_periods_s.push_back(
          number_in(periods[i], "figure_eight_periods_s[" + std::to_string(i) + "]", 0.5, 600));
  }
  if (!j.contains("conditions") || !j["conditions"].is_array() || j["conditions"].empty())
    bad("conditions", "must be a non-empty list of conditions");
  std::set<std::string> names;
  for (size_t i = 0; i < j["conditions"].size(); ++i) {
    const json& c = j["conditions"][i];
    const std::string where = "conditions[" + std::to_string(i) + "]";
    only_known(c, where, {"name", "overrides", "scale"});
    ReadinessCondition condition;
    if (!c.contains("name") || !c["name"].is_string() || c["name"].get<std::string>().empty())
      bad(where + ".name", "every condition needs a name");
    condition.name = c["name"].get<std::string>();
    // The name lands in a Markdown table and in the header's comment block.
    bool printable = condition.name.size() <= 80 && condition.name.find('|') == std::string::npos &&
                     condition.name.find("*/") == std::string::npos;
    for (char ch : condition.name) printable = printable && ch >= 0x20 && ch < 0x7f;
    if (!printable)
      bad(where + ".name", "a name is printable ASCII of at most 80 characters without '|' or \"*/\", got " + c["name"].dump());
    if (!names.insert(condition.name).second) bad(where + ".name", "\"" + condition.name + "\" is named twice");
    if (c.contains("overrides")) condition.overrides = c["overrides"];
    if (c.contains("scale") && !c["scale"].is_object())
      bad(where + ".scale", "must be an object of JSON pointers and factors, got " + c["scale"].dump());
    const json scale = c.value("scale", json::object());
    for (const auto& item : scale.items()) {
      const std::string field = where + ".scale." + item.key();
      if (!item.value().is_number() || !(item.value().get<double>() > 0) || !std::isfinite(item.value().get<double>()))
        bad(field, "a factor must be a positive number, got " + item.value().dump());
      condition.scale.emplace_back(item.key(), item.value().get<double>());
    }
    suite.conditions.push_back(std::move(condition));
  }
  return suite;
}

ReadinessSuite load_readiness_suite(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot open readiness file " + path);
  try {
    return readiness_suite_from_json(parse_json(in));
  } catch (const json::exception& e) {
    throw ConfigError("readiness file " + path + " is not valid JSON: " + e.what());
  }
}

const ReadinessSuite& default_readiness_suite() {
  static const ReadinessSuite suite = readiness_suite_from_json(parse_json(std::string(kReadinessSuiteText)));
  return suite;
}

EvaluationSetting readiness_setting(const TrainingConfig& trained, const ReadinessCondition& condition) {
  const std::string in = "readiness condition \"" + condition.name + "\": ";
  try {
    EvaluationSetting s = evaluation_setting(trained, condition.overrides);
    if (condition.scale.empty()) return s;
    json j = {{"model", model_to_json(s.model)}, {"mdp", mdp_config_to_json(s.mdp)}};
    for (const auto& [pointer, factor] : condition.scale) {
      json::json_pointer at;
      try {
        at = json::json_pointer(pointer);
      } catch (const json::exception&) {
        throw ConfigError(in + "scale key \"" + pointer + "\" is not a JSON pointer (e.g. \"/model/mass\")");
      }
      if (!j.contains(at)) throw ConfigError(in + "scale key \"" + pointer + "\" names no field of the model or MDP");
      if (scale_numbers(j[at], factor) == 0)
        throw ConfigError(in + "scale key \"" + pointer + "\" holds no number to scale");
    }
    s.model = model_from_json(j["model"]);
    mdp_config_from_json(j["mdp"], "mdp", s.mdp);
    validate_mdp_config(s.mdp);
    return s;
  } catch (const ConfigError& e) {
    if (std::string(e.what()).rfind(in, 0) == 0) throw;
    throw ConfigError(in + e.what(), e.field);
  } catch (const std::invalid_argument& e) {  // the model's own checks
    throw ConfigError(in + e.what());
  }
}

bool passes_readiness_rule(const HoverResult& hover, const ReadinessRule& rule) {
  return hover.episodes > 0 && hover.survival >= rule.min_hover_survival &&
         hover.position_error_xy_m <= rule.max_hover_error_xy_m;
}

ReadinessRun::ReadinessRun(const nn::Mlp<float>& actor, const TrainingConfig& trained, const ReadinessSuite& suite,
                           int episodes, uint64_t seed, WorkerThread* helper)
    : actor_(actor),
      suite_(suite),
      nominal_(evaluation_setting(trained, json::object())),
      episodes_(episodes),
      seed_(seed),
      helper_(helper) {
  for (const ReadinessCondition& c : suite.conditions) settings_.push_back(readiness_setting(trained, c));
  report_.rule = suite.rule;
}

bool ReadinessRun::advance() {
  if (done()) return true;
  const size_t i = static_cast<size_t>(done_);
  if (i < settings_.size()) {
    const EvaluationSetting& s = settings_[i];
    ReadinessRow row;
    row.name = suite_.conditions[i].name;
    row.episodes = evaluate_policy(actor_, s.model, s.mdp, episodes_, seed_, helper_);
    row.hover = hover_test(actor_, s.model, s.mdp, episodes_, seed_ + 1, kHoverTestSteps, helper_);
    row.passes = passes_readiness_rule(row.hover, suite_.rule);
    report_.rows.push_back(std::move(row));
    // Ready once every condition is flown and passed.
    report_.ready = report_.rows.size() == settings_.size() &&
                    std::all_of(report_.rows.begin(), report_.rows.end(), [](const ReadinessRow& r) { return r.passes; });
  } else {
    const double period = suite_.figure_eight_periods_s[i - settings_.size()];
    PolicyController controller(actor_, nominal_.mdp.actor_observation_dim(), training_clip(nominal_.mdp),
                                position_integral(nominal_.mdp, nominal_.model.dt));
    const TrackingResult t = track(nominal_.model, nominal_.mdp, LissajousTrajectory(period), controller, TrackingConditions{});
    report_.figure_eights.push_back({period, t.rmse_m, t.crashed});
  }
  ++done_;
  return done();
}

ReadinessReport run_readiness(const nn::Mlp<float>& actor, const TrainingConfig& trained, const ReadinessSuite& suite,
                              int episodes, uint64_t seed, WorkerThread* helper,
                              const std::function<void(int, int)>& progress) {
  ReadinessRun run(actor, trained, suite, episodes, seed, helper);
  while (!run.done()) {
    run.advance();
    if (progress) progress(run.done_pieces(), run.total());
  }
  return run.report();
}

json readiness_to_json(const ReadinessReport& report) {
  json rows = json::array();
  for (const ReadinessRow& r : report.rows)
    rows.push_back({{"name", r.name},
                    {"passes", r.passes},
                    {"episode_length_mean", r.episodes.length_mean},
                    {"hover_survival", r.hover.survival},
                    // A hover test nobody survived has no error: null, not infinity.
                    {"hover_position_error_xy_m",
                     std::isfinite(r.hover.position_error_xy_m) ? json(r.hover.position_error_xy_m) : json(nullptr)}});
  json eights = json::array();
  for (const FigureEightRow& f : report.figure_eights)
    eights.push_back({{"period_s", f.period_s},
                      {"rmse_m", f.lost_control ? json(nullptr) : json(f.rmse_m)},
                      {"lost_control", f.lost_control}});
  return {{"ready", report.ready},
          {"rule", {{"min_hover_survival", report.rule.min_hover_survival},
                    {"max_hover_error_xy_m", report.rule.max_hover_error_xy_m}}},
          {"conditions", rows},
          {"figure_eight", eights}};
}

std::string readiness_table(const ReadinessReport& report) {
  std::string out = "| condition | episode length | hover survival | hover error xy (m) | passes |\n|---|---:|---:|---:|:---:|\n";
  int failed = 0;
  for (const ReadinessRow& r : report.rows) {
    char line[512];
    char error[32];
    if (std::isfinite(r.hover.position_error_xy_m))
      std::snprintf(error, sizeof error, "%.3f", r.hover.position_error_xy_m);
    else
      std::snprintf(error, sizeof error, "-");
    std::snprintf(line, sizeof line, "| %s | %.1f | %.1f %% | %s | %s |\n", r.name.c_str(), r.episodes.length_mean,
                  100 * r.hover.survival, error, r.passes ? "yes" : "NO");
    out += line;
    failed += r.passes ? 0 : 1;
  }
  if (!report.figure_eights.empty()) {
    out += "\n| figure eight (1 m, four cycles) | RMSE (m) |\n|---|---:|\n";
    for (const FigureEightRow& f : report.figure_eights) {
      char line[128];
      if (f.lost_control)
        std::snprintf(line, sizeof line, "| period %.1f s | lost control |\n", f.period_s);
      else
        std::snprintf(line, sizeof line, "| period %.1f s | %.3f |\n", f.period_s, f.rmse_m);
      out += line;
    }
    out += "\n";
  }
  char verdict[256];
  std::snprintf(verdict, sizeof verdict,
                "%s: %d of %zu conditions pass (hover survival >= %.0f %%, hover error xy <= %.3f m)\n",
                report.ready ? "ready" : "NOT ready", static_cast<int>(report.rows.size()) - failed, report.rows.size(),
                100 * report.rule.min_hover_survival, report.rule.max_hover_error_xy_m);
  return out + verdict;
}

std::vector<std::string> readiness_notes(const ReadinessReport& report) {
  std::vector<std::string> lines;
  const std::string table = readiness_table(report);
  size_t at = 0;
  while (at < table.size()) {
    const size_t end = table.find('\n', at);
    const std::string line = table.substr(at, end - at);
    if (!line.empty()) lines.push_back(line);
    at = end == std::string::npos ? table.size() : end + 1;
  }
  return lines;
}

}  // namespace rotorlab
