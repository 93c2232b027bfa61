// The airframe presets on the command line: `rotorlab model list|show`, and `--model` on
// the commands that fly (train, eval with --perturb, simulate).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/rotorlab_cli.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using rotorlab_cli_test::run;

TEST(ModelCommand, ListsAndShowsThePresets) {
  std::string out;
  ASSERT_EQ(run("model list", &out), 0) << out;
  EXPECT_NE(out.find("crazyflie "), std::string::npos) << out;
  EXPECT_NE(out.find("crazyflie_brushless"), std::string::npos) << out;
  ASSERT_EQ(run("model show crazyflie_brushless", &out), 0) << out;
  const json j = json::parse(out);  // the preset's file, as a user would copy it
  EXPECT_EQ(j["name"], "crazyflie_brushless");
  EXPECT_DOUBLE_EQ(j["mass"].get<double>(), 0.04338);
  EXPECT_NE(run("model show crazyflie_b", &out), 0);
  EXPECT_NE(out.find("neither a preset (crazyflie, crazyflie_brushless) nor a model JSON file"), std::string::npos)
      << out;
}

TEST(ModelCommand, ShowChecksAUsersFileAndNamesTheBadField) {
  const fs::path path = fs::path(testing::TempDir()) / ("bad_model_" + std::to_string(::getpid()) + ".json");
  std::string out;
  ASSERT_EQ(run("model show crazyflie", &out), 0);
  json j = json::parse(out);
  j["motor_time_constant"] = -0.1;
  std::ofstream(path) << j.dump();
  EXPECT_NE(run("model show " + path.string(), &out), 0);
  EXPECT_NE(out.find("model field \"motor_time_constant\": must be positive, got -0.1"), std::string::npos) << out;
  fs::remove(path);
}

TEST(ModelCommand, TrainAndEvalFlyTheChosenAirframe) {
  const fs::path base = fs::path(testing::TempDir()) / ("model_train_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base);
  std::ofstream(base / "small.json") << R"({"td3": {"critic_warmup": 1000, "actor_warmup": 2000, "batch_size": 64}})";
  std::string out;
  ASSERT_EQ(run("train --model crazyflie_brushless --out " + (base / "run").string() +
                    " --steps 3000 --eval-interval 3000 --eval-episodes 8 --config " + (base / "small.json").string(),
                &out),
            0)
      << out;
  std::ifstream config(base / "run" / "config.json");
  EXPECT_EQ(json::parse(config)["model"]["name"], "crazyflie_brushless");
  std::ifstream header(base / "run" / "policy.h");
  const std::string text((std::istreambuf_iterator<char>(header)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("#define ROTORLAB_POLICY_AIRFRAME \"crazyflie_brushless\""), std::string::npos);
  ASSERT_EQ(run("eval --checkpoint " + (base / "run").string() +
                    " --episodes 8 --json --model crazyflie --perturb 0.1,0.2 --perturb-models 2 --perturb-episodes 2",
                &out),
            0)
      << out;
  const json e = json::parse(out);
  EXPECT_EQ(e["model"], "crazyflie");
  ASSERT_EQ(e["perturbed"].size(), 2u);
  EXPECT_DOUBLE_EQ(e["perturbed"][1]["spread"].get<double>(), 0.2);
  EXPECT_EQ(e["perturbed"][1]["models"], 2);
  for (const char* key : {"hover_survival", "worst_model_hover_survival", "hover_position_error_m",
                          "hover_position_error_xy_m", "episode_length_mean"})
    EXPECT_TRUE(e["perturbed"][0].contains(key)) << key;
  EXPECT_NE(run("eval --checkpoint " + (base / "run").string() + " --perturb 1.5", &out), 0);
  EXPECT_NE(run("train --resume " + (base / "run").string() + " --model crazyflie", &out), 0);
  EXPECT_NE(out.find("--model"), std::string::npos) << out;
  fs::remove_all(base);
}
