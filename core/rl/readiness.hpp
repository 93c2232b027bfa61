#pragma once
// Flight readiness: how a policy flies drones that are not the model it trained on. A real
// Crazyflie carries a battery and decks, its motors and props age, its state estimate
// arrives late. The suite is data (configs/readiness.json, compiled in; a user may pass their
// own): named conditions, each flown with eval's full evaluation (its episodes and the 20 s
// hover test) under the paper's conditions with the condition's changes, and one pass rule
// on the hover test that every condition is held to; and the figure eight at a few periods
// (what a user sees on the page's figure-eight buttons), reported without a rule.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/rl/evaluation.hpp"
#include "core/rl/training_config.hpp"

namespace rotorlab {

// The evaluation setting (evaluation_setting: the paper's conditions) with `overrides`
// applied ({"mdp": {...}, "model": {...}}), then every number under each `scale` entry's
// JSON pointer into {"model": ..., "mdp": ...} multiplied by its factor ("/model/mass": 1.2).
struct ReadinessCondition {
  std::string name;
  nlohmann::json overrides = nlohmann::json::object();
  std::vector<std::pair<std::string, double>> scale;
};

struct ReadinessRule {
  double min_hover_survival = 0.99;
  double max_hover_error_xy_m = 0.03;
};

struct ReadinessSuite {
  std::vector<ReadinessCondition> conditions;
  ReadinessRule rule;
  std::vector<double> figure_eight_periods_s;  // flown as `rotorlab track` flies them (four cycles, 1 m)
};

// {"rule": {...}, "conditions": [{"name", "overrides", "scale"}, ...]} ("about" is a
// comment). Throws ConfigError naming the field ("conditions[3].scale", "rule.min_hover_survival").
ReadinessSuite readiness_suite_from_json(const nlohmann::json& j);
ReadinessSuite load_readiness_suite(const std::string& path);
// configs/readiness.json as shipped.
const ReadinessSuite& default_readiness_suite();

// The model and MDP a condition flies for a policy trained with `trained`. Throws ConfigError
// naming the condition when its changes make no valid model or MDP.
EvaluationSetting readiness_setting(const TrainingConfig& trained, const ReadinessCondition& condition);

struct ReadinessRow {
  std::string name;
  EvaluationResult episodes;
  HoverResult hover;
  bool passes = false;
};

struct FigureEightRow {
  double period_s = 0;
  double rmse_m = 0;  // infinite when control was lost
  bool lost_control = false;
};

struct ReadinessReport {
  std::vector<ReadinessRow> rows;
  std::vector<FigureEightRow> figure_eights;
  ReadinessRule rule;
  bool ready = false;  // every condition flown, and every one passes
};

bool passes_readiness_rule(const HoverResult& hover, const ReadinessRule& rule);

// The suite in pieces, one condition or figure eight per advance() (for a driver with a time
// budget, the browser's worker), the same numbers as run_readiness. Every condition's
// setting is made at construction, so a bad one throws before anything is flown. It keeps
// a copy of the actor.
class ReadinessRun {
 public:
  ReadinessRun(const nn::Mlp<float>& actor, const TrainingConfig& trained, const ReadinessSuite& suite, int episodes,
               uint64_t seed, WorkerThread* helper = nullptr);
  bool advance();  // flies the next piece; true once all are flown
  bool done() const { return done_ == total(); }
  int done_pieces() const { return done_; }
  int total() const { return static_cast<int>(settings_.size() + suite_.figure_eight_periods_s.size()); }
  const ReadinessReport& report() const { return report_; }

 private:
  nn::Mlp<float> actor_;
  ReadinessSuite suite_;
  std::vector<EvaluationSetting> settings_;
  EvaluationSetting nominal_;
  int episodes_;
  uint64_t seed_;
  WorkerThread* helper_;
  int done_ = 0;
  ReadinessReport report_;
};

// Flies every condition (`episodes` episodes from `seed`, the hover test from seed + 1, as
// eval does), then the figure eights on the nominal setting; progress(done, total) after
// each piece.
ReadinessReport run_readiness(const nn::Mlp<float>& actor, const TrainingConfig& trained, const ReadinessSuite& suite,
                              int episodes, uint64_t seed, WorkerThread* helper = nullptr,
                              const std::function<void(int, int)>& progress = {});

nlohmann::json readiness_to_json(const ReadinessReport& report);
// Markdown tables, one row per condition and per figure eight, and the verdict.
std::string readiness_table(const ReadinessReport& report);
// The same as lines for a policy header's comment block (policy_header.hpp, notes).
std::vector<std::string> readiness_notes(const ReadinessReport& report);

}  // namespace rotorlab
