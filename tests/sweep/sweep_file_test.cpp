// The sweep file: what a valid one resolves to, and that every kind of mistake is
// reported with the file's line and the reason (also through `rotorlab sweep run`).
#include <gtest/gtest.h>

#include "core/sweep/sweep_definition.hpp"
#include "sweep_test_support.hpp"

using namespace rotorlab;
using namespace sweep_test;

namespace {

// The error message parse_sweep gives for `text`, or "" if it parses.
std::string error_of(const std::string& text) {
  try {
    parse_sweep(text, "bad.json");
  } catch (const SweepError& e) {
    return e.what();
  }
  return "";
}

const char* kValid = R"({
  "steps": 5000,
  "seeds": {"first": 3, "count": 2},
  "checkpoints": [1000, 5000],
  "eval_interval": 500,
  "base": {"td3": {"batch_size": 64}},
  "configurations": [
    {"name": "baseline"},
    {"name": "no_history", "label": "Action history", "overrides": {"mdp": {"action_history": 0}, "td3": {"batch_size": 32}}}
  ]
})";

}  // namespace

TEST(SweepFile, ResolvesConfigurationsSeedsAndRuns) {
  const SweepDefinition s = parse_sweep(kValid, "valid.json");
  EXPECT_EQ(s.steps, 5000);
  EXPECT_EQ(s.seeds, (std::vector<uint64_t>{3, 4}));
  EXPECT_EQ(s.checkpoints, (std::vector<int64_t>{1000, 5000}));
  ASSERT_EQ(s.configurations.size(), 2u);
  EXPECT_EQ(s.configurations[0].label, "baseline");  // the name when no label is given
  EXPECT_EQ(s.configurations[0].config.mdp.action_history, 32);
  EXPECT_EQ(s.configurations[0].config.td3.batch_size, 64);  // from the base
  EXPECT_EQ(s.configurations[1].config.mdp.action_history, 0);
  EXPECT_EQ(s.configurations[1].config.td3.batch_size, 32);  // overrides win over the base
  EXPECT_EQ(s.configurations[1].config.total_steps, 5000);  // the sweep's steps
  ASSERT_EQ(s.run_count(), 4u);
  EXPECT_EQ(s.configuration_of(3).name, "no_history");
  EXPECT_EQ(s.seed_of(3), 4u);
  // The normalised form reads back as the same sweep.
  EXPECT_EQ(sweep_to_json(parse_sweep(sweep_to_json(s).dump(2), "normalised")), sweep_to_json(s));
}

TEST(SweepFile, SyntaxErrorsNameTheLine) {
  EXPECT_EQ(error_of("{\n  \"steps\": 5000,\n  \"seeds\": [1, 2,]\n}").rfind("bad.json:3: not valid JSON: syntax error", 0), 0u)
      << error_of("{\n  \"steps\": 5000,\n  \"seeds\": [1, 2,]\n}");
  EXPECT_EQ(error_of("{\n  \"steps\": 5000\n  \"seeds\": [1]\n}").rfind("bad.json:3: not valid JSON", 0), 0u);
}

TEST(SweepFile, ConfigurationMistakesNameTheLineAndTheField) {
  std::string text = kValid;
  text.replace(text.find("\"action_history\": 0"), 19, "\"action_histroy\": 0");
  EXPECT_EQ(error_of(text),
            "bad.json:9: configuration \"no_history\": config field \"mdp.action_histroy\": unknown field");
  text = kValid;
  text.replace(text.find("\"batch_size\": 64"), 16, "\"batch_size\": 0");
  EXPECT_NE(error_of(text).find("bad.json:6: configuration \"baseline\": config field \"td3.batch_size\": must be positive"),
            std::string::npos)
      << error_of(text);
  text = kValid;
  text.replace(text.find("\"action_history\": 0"), 19, "\"action_history\": true");
  EXPECT_NE(error_of(text).find("bad.json:9: "), std::string::npos);
  EXPECT_NE(error_of(text).find("must be an integer"), std::string::npos) << error_of(text);
}

TEST(SweepFile, SweepMistakesNameTheLine) {
  const auto replaced = [](const std::string& from, const std::string& to) {
    std::string text = kValid;
    text.replace(text.find(from), from.size(), to);
    return error_of(text);
  };
  EXPECT_EQ(replaced("\"eval_interval\"", "\"eval_intervall\""),
            "bad.json:5: unknown field \"eval_intervall\" (known: base, checkpoint_interval, checkpoints, configurations, "
            "description, eval_episodes, eval_interval, evaluation_overrides, hover_episodes, keep_checkpoints, seeds, "
            "steps)");
  EXPECT_EQ(replaced("[1000, 5000]", "[1000,\n 1250]"),
            "bad.json:5: checkpoint 1250 is not a multiple of eval_interval 500, so no evaluation happens there");
  EXPECT_EQ(replaced("[1000, 5000]", "[1000, 6000]"), "bad.json:4: checkpoint 6000 is after the end of training (steps 5000)");
  EXPECT_EQ(replaced("\"no_history\"", "\"baseline\""), "bad.json:9: configuration \"baseline\" is defined twice");
  EXPECT_EQ(replaced("\"no_history\"", "\"no history\""),
            "bad.json:9: configuration names are directory names: letters, digits, '_', '-' and '.', not starting with "
            "'.'; got \"no history\"");
  EXPECT_EQ(replaced("{\"mdp\": {\"action_history\": 0}", "{\"seed\": 7, \"mdp\": {\"action_history\": 0}"),
            "bad.json:9: \"seed\" is set per run from the sweep's seeds");
  EXPECT_EQ(replaced("{\"first\": 3, \"count\": 2}", "\"many\""),
            "bad.json:3: seeds must be a list [1, 2, ...] or {\"first\": 1, \"count\": 10}, got \"many\"");
  EXPECT_EQ(replaced("\"steps\": 5000,", "\"steps\": -5,"), "bad.json:2: steps must be a positive integer up to 100000000, got -5");
  EXPECT_EQ(replaced("\"steps\": 5000,", ""), "bad.json:1: \"steps\" is missing: the training steps of every run");
}

TEST(SweepFile, EvaluationOverridesAreCheckedForEveryConfiguration) {
  std::string text = kValid;
  text.replace(text.find("  \"base\""), 2, "  \"evaluation_overrides\": {\"mdp\": {\"action_history\": 0}},\n  ");
  EXPECT_EQ(error_of(text),
            "bad.json:6: evaluation_overrides for configuration \"baseline\": config field \"mdp.action_history\": the "
            "evaluation must keep the policy's observation (32 actions of history)");
  text = kValid;
  text.replace(text.find("  \"base\""), 2, "  \"evaluation_overrides\": {\"mdp\": {\"rotor_delay\": true}},\n  ");
  EXPECT_EQ(error_of(text), "");
}

TEST(SweepFile, TheCommandRejectsAMalformedFileWithLineAndReason) {
  const fs::path dir = fresh_dir("malformed");
  std::ofstream(dir / "bad.json") << "{\n  \"steps\": 1000,\n  \"seeds\": [1],\n  \"configurations\": [\n"
                                     "    {\"name\": \"a\", \"overrides\": {\"mdp\": {\"curriculum\": 1}}}\n  ]\n}\n";
  std::string out;
  EXPECT_EQ(rotorlab_cli("sweep run " + (dir / "bad.json").string() + " --out " + (dir / "out").string(), &out), 1);
  EXPECT_NE(out.find((dir / "bad.json").string() +
                     ":5: configuration \"a\": config field \"mdp.curriculum\": must be true or false, got 1"),
            std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(dir / "out")) << "nothing is created for a rejected sweep";
}

TEST(SweepFile, TheShippedSweepsAreValid) {
  for (const char* name : {"paper_ablation.json", "ablation_300k.json"}) {
    const SweepDefinition s = load_sweep_file(std::string(ROTORLAB_SOURCE_DIR) + "/sweeps/" + name);
    EXPECT_EQ(s.configurations.front().name, "baseline") << name;
  }
  const SweepDefinition paper = load_sweep_file(std::string(ROTORLAB_SOURCE_DIR) + "/sweeps/paper_ablation.json");
  EXPECT_EQ(paper.configurations.size(), 10u);  // reference section 4
  EXPECT_EQ(paper.seeds.size(), 50u);
  EXPECT_EQ(paper.checkpoints, (std::vector<int64_t>{300000, 3000000}));
  EXPECT_FALSE(paper.configurations.back().config.mdp.curriculum);
  EXPECT_FALSE(paper.configurations.back().config.mdp.asymmetric_critic);
  // The recipe against the paper's training configuration: the defaults, and the preset.
  const SweepDefinition recipe = load_sweep_file(std::string(ROTORLAB_SOURCE_DIR) + "/sweeps/recipe_300k.json");
  ASSERT_EQ(recipe.configurations.size(), 2u);
  EXPECT_EQ(recipe.seeds.size(), 20u);
  const auto sections = [](const rotorlab::TrainingConfig& c) {
    const nlohmann::json j = rotorlab::training_config_to_json(c);
    // Not total_steps: the sweep's own step count.
    return nlohmann::json{{"mdp", j["mdp"]}, {"td3", j["td3"]}, {"hidden_units", j["hidden_units"]}, {"activation", j["activation"]}};
  };
  EXPECT_EQ(sections(recipe.configurations[0].config), sections(rotorlab::TrainingConfig{}));
  EXPECT_EQ(sections(recipe.configurations[1].config), sections(rotorlab::paper_training_config()));
  // The paper's ablation removes components from the paper's configuration, not the recipe's.
  EXPECT_EQ(sections(paper.configurations.front().config), sections(rotorlab::paper_training_config()));
  // The airframes: a preset named in the overrides becomes that model.
  const SweepDefinition airframes = load_sweep_file(std::string(ROTORLAB_SOURCE_DIR) + "/sweeps/airframes_300k.json");
  ASSERT_EQ(airframes.configurations.size(), 3u);
  EXPECT_EQ(airframes.configurations[0].config.model.name, "crazyflie");
  EXPECT_EQ(airframes.configurations[1].config.model.name, "crazyflie_brushless");
  EXPECT_EQ(airframes.configurations[2].config.model.name, "crazyflie_brushless");
  EXPECT_FLOAT_EQ(airframes.configurations[2].config.mdp.randomisation.mass, 0.2f);
  EXPECT_FALSE(airframes.configurations[1].config.mdp.randomisation.any());
}
