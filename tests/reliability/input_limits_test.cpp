// Class 3: every number is checked where it enters, with the field's name and its limit,
// before anything is allocated or trained.
#include <gtest/gtest.h>

#include "core/rl/training_config.hpp"
#include "tests/reliability/reliability_support.hpp"

using namespace reliability;

namespace {

std::string config_error(const std::string& json) {
  try {
    rotorlab::training_config_from_json(nlohmann::json::parse(json));
  } catch (const rotorlab::ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(InputLimits, ConfigurationValuesNameTheFieldAndLimit) {
  EXPECT_TRUE(contains(config_error(R"({"td3": {"actor_optimizer": {"learning_rate": 1e39}}})"),
                       "\"td3.actor_optimizer.learning_rate\": must be at most 3.4e38"));
  EXPECT_TRUE(contains(config_error(R"({"td3": {"critic_optimizer": {"epsilon": 0}}})"),
                       "\"td3.critic_optimizer.epsilon\": must be positive"));
  EXPECT_TRUE(contains(config_error(R"({"td3": {"actor_optimizer": {"beta2": 1}}})"), "\"td3.actor_optimizer.beta2\""));
  for (const char* noise : {"noise_position", "noise_orientation", "noise_linear_velocity", "noise_angular_velocity",
                            "disturbance_force", "disturbance_torque", "initial_position"}) {
    const std::string e = config_error(std::string(R"({"mdp": {")") + noise + R"(": -0.1}})");
    EXPECT_TRUE(contains(e, std::string("\"mdp.") + noise + "\": must not be negative")) << e;
  }
  for (const char* noise : {"target_noise", "target_noise_clip", "exploration_noise"}) {
    const std::string e = config_error(std::string(R"({"td3": {")") + noise + R"(": -1}})");
    EXPECT_TRUE(contains(e, std::string("\"td3.") + noise + "\": must not be negative")) << e;
  }
  EXPECT_TRUE(contains(config_error(R"({"td3": {"batch_size": 1000000000}})"), "\"td3.batch_size\": must be at most 65536"));
  EXPECT_TRUE(contains(config_error(R"({"hidden_units": 100000})"), "\"hidden_units\": must be at most 4096"));
  EXPECT_TRUE(contains(config_error(R"({"total_steps": 2147483648})"), "\"total_steps\": must be at most 100000000"));
  // Integers beyond the field's type are refused, not wrapped.
  EXPECT_TRUE(contains(config_error(R"({"td3": {"batch_size": 4294967297}})"), "\"td3.batch_size\": must be an integer from"));
  EXPECT_TRUE(contains(config_error(R"({"mdp": {"episode_steps": -4294967295}})"), "\"mdp.episode_steps\""));
  EXPECT_TRUE(contains(config_error(R"({"seed": -1})"), "\"seed\": must be a non-negative integer"));
}

TEST(InputLimits, CommandLineNumbersNameTheOptionAndLimit) {
  const fs::path dir = fresh_dir("input_limits");
  std::string out;
  EXPECT_NE(run("train --seed -1 --steps 1000 --out " + (dir / "a").string(), &out), 0);
  EXPECT_TRUE(contains(out, "--seed")) << out;
  EXPECT_TRUE(contains(out, "must be a whole number from 0 to 18446744073709551615, got -1")) << out;
  EXPECT_NE(run("train --steps 2147483648 --out " + (dir / "b").string(), &out), 0);
  EXPECT_TRUE(contains(out, "must be a whole number from 1 to 100000000, got 2147483648")) << out;
  EXPECT_NE(run("train --steps 0 --out " + (dir / "c").string(), &out), 0);
  EXPECT_FALSE(contains(out, "1797693")) << out;
  EXPECT_NE(run("train --steps 1e5 --out " + (dir / "c").string(), &out), 0);
  EXPECT_TRUE(contains(out, "got 1e5")) << out;
  for (const char* name : {"a", "b", "c"}) EXPECT_FALSE(fs::exists(dir / name)) << name;

  EXPECT_NE(run("track --controller pid --seeds 1000000000", &out), 0);
  EXPECT_TRUE(contains(out, "--seeds")) << out;
  EXPECT_TRUE(contains(out, "from 1 to 1000")) << out;
  EXPECT_NE(run("eval --checkpoint x --episodes 0", &out), 0);
  EXPECT_TRUE(contains(out, "from 1 to 100000, got 0")) << out;
  EXPECT_NE(run("eval --checkpoint x --seed -5", &out), 0);
  EXPECT_TRUE(contains(out, "got -5")) << out;
  EXPECT_NE(run("track --controller pid --crash-distance nan", &out), 0);
  EXPECT_TRUE(contains(out, "must be a number from")) << out;
}

TEST(InputLimits, ConfigFileOverflowsAreRefusedBeforeTraining) {
  const fs::path dir = fresh_dir("input_limits_config");
  const fs::path config = dir / "lr.json";
  write_file(config, R"({"td3": {"critic_optimizer": {"learning_rate": 1e39}}})");
  std::string out;
  EXPECT_NE(run("train --config " + config.string() + " --out " + (dir / "run").string(), &out), 0);
  EXPECT_TRUE(contains(out, "td3.critic_optimizer.learning_rate")) << out;
  EXPECT_FALSE(fs::exists(dir / "run"));
}

TEST(InputLimits, ANumberBeyondADoubleNamesTheFileAndTheField) {
  // nlohmann's own message named neither ("number overflow parsing '1e400'").
  const fs::path dir = fresh_dir("input_limits_overflow");
  std::string model = read_file(fs::path(ROTORLAB_SOURCE_DIR) / "models" / "crazyflie.json");
  const size_t at = model.find("\"mass\": ");
  ASSERT_NE(at, std::string::npos);
  model.insert(at + 8, "1e400, \"was\": ");
  write_file(dir / "model.json", model);
  write_file(dir / "config.json", R"({"td3": {"batch_size": 1e400}})");
  std::string out;
  EXPECT_NE(run("model show " + (dir / "model.json").string(), &out), 0);
  EXPECT_TRUE(contains(out, "model.json is not valid JSON")) << out;
  EXPECT_TRUE(contains(out, "the value of field \"mass\"")) << out;
  EXPECT_NE(run("train --config " + (dir / "config.json").string() + " --out " + (dir / "run").string(), &out), 0);
  EXPECT_TRUE(contains(out, "config.json is not valid JSON")) << out;
  EXPECT_TRUE(contains(out, "the value of field \"batch_size\"")) << out;
  EXPECT_FALSE(fs::exists(dir / "run"));
}

TEST(InputLimits, SweepSizesAreBounded) {
  const fs::path dir = fresh_dir("input_limits_sweep");
  const fs::path file = dir / "huge.json";
  write_file(file, R"({"steps": 1000, "seeds": {"first": 1, "count": 1000000000},
    "configurations": [{"name": "a"}]})");
  std::string out;
  EXPECT_NE(run("sweep run " + file.string() + " --out " + (dir / "out").string(), &out), 0);
  EXPECT_TRUE(contains(out, "huge.json:1: seeds.count must be a positive integer up to 100000")) << out;
  EXPECT_FALSE(fs::exists(dir / "out"));
  std::string configurations;
  for (int i = 0; i < 101; ++i) configurations += (i ? "," : "") + std::string("{\"name\": \"c") + std::to_string(i) + "\"}";
  write_file(file, R"({"steps": 1000, "seeds": {"first": 1, "count": 1000}, "configurations": [)" + configurations + "]}");
  EXPECT_NE(run("sweep run " + file.string() + " --out " + (dir / "out").string(), &out), 0);
  EXPECT_TRUE(contains(out, "at most 100000 runs (configurations x seeds), this one 101000")) << out;
  write_file(file, R"({"steps": 2147483648, "seeds": [1], "configurations": [{"name": "a"}]})");
  EXPECT_NE(run("sweep run " + file.string() + " --out " + (dir / "out").string(), &out), 0);
  EXPECT_TRUE(contains(out, "steps must be a positive integer up to 100000000")) << out;
}

// Found by fuzz_sweep_file: a file whose JSON is not an object ended in an uncaught
// std::out_of_range from the message's own formatting.
TEST(InputLimits, SweepFileThatIsNotAnObjectIsNamed) {
  const fs::path dir = fresh_dir("input_limits_sweep_scalar");
  std::string out;
  for (const char* text : {"1", "[]", "\"sweep\"", "null"}) {
    write_file(dir / "scalar.json", text);
    EXPECT_NE(run("sweep run " + (dir / "scalar.json").string() + " --out " + (dir / "out").string(), &out), 0) << text;
    EXPECT_TRUE(contains(out, "scalar.json:1: the sweep must be an object")) << out;
  }
}

TEST(InputLimits, RewardTermsAndSimulatedRotorSpeedsStayInRange) {
  // A reward scale of 3e38 passed and overflowed the float returns; a negative one turns
  // the cost into a bonus.
  EXPECT_TRUE(contains(config_error(R"({"mdp": {"reward_scale": 3e38}})"), "\"mdp.reward.scale\": must be from 0 to 1000000"));
  EXPECT_TRUE(contains(config_error(R"({"mdp": {"reward_scale": -1}})"), "\"mdp.reward.scale\": must be from 0 to 1000000"));
  EXPECT_TRUE(contains(config_error(R"({"mdp": {"reward_constant": -1e9}})"), "\"mdp.reward.constant\": must be from -1000000"));
  EXPECT_EQ(config_error(R"({"mdp": {"reward_scale": 0.5, "reward_constant": 2}})"), "(accepted)");
  // simulate's start state: rotor speeds outside the model's range (the dynamics clamp to
  // it after each step, so such a start is no state of the model).
  const std::string start =
      R"({"state":{"position":[0,0,0],"orientation":[1,0,0,0],"linear_velocity":[0,0,0],"angular_velocity":[0,0,0],"rpm":[)";
  for (const char* rpm : {"-5,0,0,0", "0,0,30000,0"}) {
    std::string out;
    const fs::path input = fresh_dir("input_limits_rpm") / "rollout.jsonl";
    write_file(input, start + rpm + R"(]},"actions":[[0,0,0,0]]})" + "\n");
    EXPECT_NE(run("simulate " + input.string(), &out), 0) << out;
    EXPECT_TRUE(contains(out, "must be within the model's RPM range [0, 21702]")) << out;
  }
}
