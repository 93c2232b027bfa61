// The flight readiness suite (core/rl/readiness.hpp): the shipped file, what each condition
// changes, a condition's row as eval's own numbers, bad suite files refused in words, and
// `rotorlab eval --readiness`.
#include "core/rl/readiness.hpp"

#include <gtest/gtest.h>

#include "core/control/policy_controller.hpp"
#include "core/control/tracking.hpp"
#include "core/control/trajectory.hpp"
#include "core/mdp/position_integral.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "core/util/json_limits.hpp"
#include "core/util/random.hpp"
#include "tests/rotorlab_cli.hpp"

namespace rotorlab {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kShippedSuite = std::string(ROTORLAB_SOURCE_DIR) + "/configs/readiness.json";

const ReadinessCondition& named(const ReadinessSuite& suite, const std::string& name) {
  for (const auto& c : suite.conditions)
    if (c.name == name) return c;
  throw std::runtime_error("no condition " + name);
}

std::string error_of(const json& j) {
  try {
    readiness_suite_from_json(j);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Readiness, TheCompiledInSuiteIsTheShippedFile) {
  const ReadinessSuite& built_in = default_readiness_suite();
  const ReadinessSuite file = load_readiness_suite(kShippedSuite);
  ASSERT_EQ(built_in.conditions.size(), file.conditions.size());
  for (size_t i = 0; i < file.conditions.size(); ++i) {
    EXPECT_EQ(built_in.conditions[i].name, file.conditions[i].name);
    EXPECT_EQ(built_in.conditions[i].overrides, file.conditions[i].overrides);
    EXPECT_EQ(built_in.conditions[i].scale, file.conditions[i].scale);
  }
  EXPECT_EQ(file.rule.min_hover_survival, 0.99);
  EXPECT_EQ(file.rule.max_hover_error_xy_m, 0.03);
  EXPECT_EQ(file.conditions.front().name, "nominal");
  EXPECT_EQ(built_in.figure_eight_periods_s, file.figure_eight_periods_s);
  EXPECT_EQ(file.figure_eight_periods_s, (std::vector<double>{15, 5.5, 3.5}));
}

TEST(Readiness, EachConditionChangesWhatItSays) {
  const ReadinessSuite& suite = default_readiness_suite();
  const TrainingConfig trained;
  const EvaluationSetting paper = evaluation_setting(trained, json::object());
  const EvaluationSetting nominal = readiness_setting(trained, named(suite, "nominal"));
  EXPECT_EQ(nominal.model.mass, paper.model.mass);
  EXPECT_EQ(nominal.mdp.observation_delay, 0);

  const EvaluationSetting heavy = readiness_setting(trained, named(suite, "mass +20 % (battery, decks)"));
  EXPECT_DOUBLE_EQ(heavy.model.mass, 1.2 * paper.model.mass);
  EXPECT_EQ(heavy.model.inertia, paper.model.inertia);  // nothing else
  const EvaluationSetting stiff = readiness_setting(trained, named(suite, "inertia +30 %"));
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(stiff.model.inertia(i, i), 1.3 * paper.model.inertia(i, i));
  const EvaluationSetting weak = readiness_setting(trained, named(suite, "thrust -15 % (aged motors and props)"));
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(weak.model.thrust_curve[i], 0.85 * paper.model.thrust_curve[i]);
  const EvaluationSetting noisy = readiness_setting(trained, named(suite, "observation noise x3"));
  EXPECT_FLOAT_EQ(noisy.mdp.noise_position, 3 * paper.mdp.noise_position);
  EXPECT_FLOAT_EQ(noisy.mdp.noise_angular_velocity, 3 * paper.mdp.noise_angular_velocity);
  EXPECT_EQ(readiness_setting(trained, named(suite, "state 2 steps late")).mdp.observation_delay, 2);
  EXPECT_EQ(readiness_setting(trained, named(suite, "position and velocity 5 steps late")).mdp.position_velocity_delay, 5);
  EXPECT_FLOAT_EQ(readiness_setting(trained, named(suite, "steady push 0.2 of the weight from the side")).mdp.steady_push.x,
                  0.2f);
  EXPECT_FLOAT_EQ(
      readiness_setting(trained, named(suite, "battery sag: thrust falling by 15 % over the flight")).mdp.thrust_sag, 0.15f);
  // The paper's conditions under every change: the recipe's shorter training episodes do not fly here.
  EXPECT_EQ(heavy.mdp.short_episode_steps, paper.mdp.short_episode_steps);
}

TEST(Readiness, AConditionsRowIsEvalsOwnNumbersUnderItsSetting) {
  nn::Mlp<float> actor({146, 16, 16, 4}, nn::Activation::fast_tanh, nn::Activation::fast_tanh);
  Rng rng(7);
  auto uniform = [&] { return rng.uniform(); };
  actor.init(uniform);
  const TrainingConfig trained;
  ReadinessSuite suite = readiness_suite_from_json(
      json::parse(R"({"rule": {"min_hover_survival": 0, "max_hover_error_xy_m": 10},
                      "conditions": [{"name": "nominal"}, {"name": "late", "overrides": {"mdp": {"observation_delay": 1}}}],
                      "figure_eight_periods_s": [5.5]})"));
  // In pieces: not ready before every condition is flown, whatever the first one gave.
  ReadinessRun pieces(actor, trained, suite, 8, 99);
  EXPECT_FALSE(pieces.report().ready);
  pieces.advance();
  EXPECT_FALSE(pieces.report().ready);
  int calls = 0;
  const ReadinessReport r = run_readiness(actor, trained, suite, 8, 99, nullptr, [&](int done, int total) {
    EXPECT_EQ(done, ++calls);
    EXPECT_EQ(total, 3);  // two conditions and a figure eight
  });
  ASSERT_EQ(r.rows.size(), 2u);
  const EvaluationSetting s = evaluation_setting(trained, json::object());
  const EvaluationResult e = evaluate_policy(actor, s.model, s.mdp, 8, 99);
  const HoverResult h = hover_test(actor, s.model, s.mdp, 8, 100);
  EXPECT_EQ(r.rows[0].episodes.length_mean, e.length_mean);
  EXPECT_EQ(r.rows[0].hover.survival, h.survival);
  EXPECT_EQ(r.rows[0].hover.position_error_xy_m, h.position_error_xy_m);
  // A random network falls: the rule decides, and the report is ready only if every row passes.
  EXPECT_EQ(r.rows[0].passes, passes_readiness_rule(h, suite.rule));
  EXPECT_EQ(r.ready, r.rows[0].passes && r.rows[1].passes);
  HoverResult fell;
  fell.episodes = 8;
  fell.survival = 0.5;
  fell.position_error_xy_m = 0.01;
  EXPECT_FALSE(passes_readiness_rule(fell, ReadinessRule{}));
  fell.survival = 1;
  EXPECT_TRUE(passes_readiness_rule(fell, ReadinessRule{}));
  fell.position_error_xy_m = 0.031;
  EXPECT_FALSE(passes_readiness_rule(fell, ReadinessRule{}));
  // The figure eight as `rotorlab track` flies it: the same numbers.
  ASSERT_EQ(r.figure_eights.size(), 1u);
  PolicyController controller(actor, s.mdp.actor_observation_dim(), training_clip(s.mdp), position_integral(s.mdp, s.model.dt));
  const TrackingResult t = track(s.model, s.mdp, LissajousTrajectory(5.5), controller, TrackingConditions{});
  EXPECT_EQ(r.figure_eights[0].lost_control, t.crashed);
  EXPECT_EQ(r.figure_eights[0].rmse_m, t.rmse_m);
  const json j = readiness_to_json(r);
  EXPECT_EQ(j["figure_eight"][0]["period_s"], 5.5);
  EXPECT_EQ(j["conditions"].size(), 2u);
  EXPECT_EQ(j["conditions"][1]["name"], "late");
  EXPECT_NE(readiness_table(r).find("| late |"), std::string::npos);
}

TEST(Readiness, BadSuiteFilesAreRefusedNamingTheField) {
  EXPECT_NE(error_of(json::parse(R"({"conditions": []})")).find("\"conditions\": must be a non-empty list"), std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"conditions": [{"nmae": "x"}]})")).find("\"conditions[0].nmae\": unknown field"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"conditions": [{"name": "a"}, {"name": "a"}]})")).find("named twice"), std::string::npos);
  // A name that would break the table or the header's comment.
  EXPECT_NE(error_of(json::parse(R"({"conditions": [{"name": "x | y"}]})")).find("\"conditions[0].name\": a name is printable ASCII"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"conditions": [{"name": "end */ here"}]})")).find("without '|' or \"*/\""), std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"conditions": [{"name": "a", "scale": {"/model/mass": -1}}]})"))
                .find("\"conditions[0].scale./model/mass\": a factor must be a positive number"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"figure_eight_periods_s": [15, -1], "conditions": [{"name": "a"}]})"))
                .find("\"figure_eight_periods_s[1]\": must be from 0.5"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"rule": {"min_hover_survival": 2}, "conditions": [{"name": "a"}]})"))
                .find("\"rule.min_hover_survival\": must be from 0"),
            std::string::npos);
  // What only the configuration can tell: a pointer to nothing, a change no MDP allows.
  const TrainingConfig trained;
  const auto setting_error = [&](const char* text) {
    try {
      readiness_setting(trained, readiness_suite_from_json(json::parse(text)).conditions[0]);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(setting_error(R"({"conditions": [{"name": "wet", "scale": {"/model/weight": 2}}]})")
                .find("readiness condition \"wet\": scale key \"/model/weight\" names no field"),
            std::string::npos);
  EXPECT_NE(setting_error(R"({"conditions": [{"name": "slow", "overrides": {"mdp": {"observation_delay": 99}}}]})")
                .find("readiness condition \"slow\": config field \"mdp.observation_delay\": must be from 0 to 16"),
            std::string::npos);
  EXPECT_NE(setting_error(R"({"conditions": [{"name": "x", "scale": {"model/mass": 2}}]})").find("is not a JSON pointer"),
            std::string::npos);
}

TEST(EvalCommand, ReadinessPrintsEveryConditionAndAVerdict) {
  const fs::path base = rotorlab_cli_test::fresh_dir("readiness");
  std::ofstream(base / "small.json") << R"({"td3": {"critic_warmup": 500, "actor_warmup": 1000, "batch_size": 32}})";
  ASSERT_EQ(rotorlab_cli_test::run("train --out " + (base / "run").string() + " --steps 1500 --eval-interval 1500 " +
                                   "--eval-episodes 4 --config " + (base / "small.json").string()),
            0);
  std::string out;
  ASSERT_EQ(rotorlab_cli_test::run("eval --checkpoint " + (base / "run").string() + " --readiness --episodes 4 --json", &out), 0)
      << out;
  const json j = json::parse(out);
  EXPECT_EQ(j["conditions"].size(), default_readiness_suite().conditions.size());
  EXPECT_EQ(j["figure_eight"].size(), 3u);
  EXPECT_FALSE(j["ready"].get<bool>());  // 1500 steps do not fly
  EXPECT_EQ(j["step"], 1500);
  ASSERT_EQ(rotorlab_cli_test::run("eval --checkpoint " + (base / "run").string() + " --readiness --episodes 4", &out), 0);
  EXPECT_NE(out.find("| state 2 steps late |"), std::string::npos) << out;
  EXPECT_NE(out.find("| period 3.5 s |"), std::string::npos) << out;
  EXPECT_NE(out.find("NOT ready: "), std::string::npos) << out;
  std::ofstream(base / "mine.json") << R"({"conditions": [{"name": "heavy", "scale": {"/model/mass": "lots"}}]})";
  EXPECT_NE(rotorlab_cli_test::run("eval --checkpoint " + (base / "run").string() + " --conditions " +
                                       (base / "mine.json").string(),
                                   &out),
            0);
  EXPECT_NE(out.find("\"conditions[0].scale./model/mass\": a factor must be a positive number"), std::string::npos) << out;
  // export --readiness: the table in the header's comment, and the header still reads back.
  ASSERT_EQ(rotorlab_cli_test::run("export --checkpoint " + (base / "run").string() + " --readiness --out " +
                                   (base / "p.h").string(), &out),
            0)
      << out;
  std::ifstream in(base / "p.h");
  const std::string header((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(header.find("\n * | state 2 steps late | "), std::string::npos);
  EXPECT_NE(header.find("\n * NOT ready: "), std::string::npos);
  ASSERT_EQ(rotorlab_cli_test::run("eval --header " + (base / "p.h").string() + " --episodes 4 --json", &out), 0) << out;
  EXPECT_NE(rotorlab_cli_test::run("eval --checkpoint " + (base / "run").string() + " --readiness --perturb 0.1", &out), 0);
  EXPECT_NE(out.find("leave out --eval-overrides and --perturb"), std::string::npos) << out;
  fs::remove_all(base);
}

}  // namespace
}  // namespace rotorlab
