// The airframe presets (models/*.json): what they are made of, checked against first
// principles and the figures they were derived from (docs: models/*.json "source").
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/mdp/environment.hpp"
#include "core/rl/training_config.hpp"
#include "core/sim/model_presets.hpp"
#include "core/sim/quadrotor_dynamics.hpp"
#include "core/sim/quadrotor_model_json.hpp"
#include "mdp_test_support.hpp"

using namespace rotorlab;

namespace {

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

QuadrotorState<double> level_at_origin(double rpm) {  // still, level, at the setpoint
  QuadrotorState<double> s{};
  s.set(s.orientation(), {1, 0, 0, 0});
  s.set(s.rpm(), {rpm, rpm, rpm, rpm});
  return s;
}

}  // namespace

TEST(ModelPresets, AreTheRepositorysModelFiles) {
  const std::vector<std::string> names = model_preset_names();
  ASSERT_EQ(names, (std::vector<std::string>{"crazyflie", "crazyflie_brushless"}));
  for (const std::string& name : names) {
    EXPECT_EQ(model_preset_json(name), file_text(std::string(ROTORLAB_SOURCE_DIR) + "/models/" + name + ".json"));
    EXPECT_EQ(model_preset(name).name, name);  // found by the name it carries
    EXPECT_FALSE(model_preset(name).source.empty()) << name << " says where its numbers come from";
  }
  EXPECT_EQ(model_to_json(crazyflie_model()), model_to_json(model_preset("crazyflie")));
}

TEST(ModelPresets, UnknownNameOrFileIsRefusedNamingThePresets) {
  try {
    model_by_name_or_file("crazyflie_bl");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()),
              "model \"crazyflie_bl\" is neither a preset (crazyflie, crazyflie_brushless) nor a model JSON file");
  }
  const std::string path = testing::TempDir() + "/heavy.json";
  QuadrotorModel heavy = crazyflie_model();
  heavy.name = "heavy";
  heavy.mass = 0.05;
  save_model_file(heavy, path);
  EXPECT_EQ(model_by_name_or_file(path).mass, 0.05);
}

TEST(ModelPresets, TrainingConfigTakesAPresetsName) {
  const TrainingConfig c = training_config_from_json({{"model", "crazyflie_brushless"}});
  EXPECT_EQ(c.model.name, "crazyflie_brushless");
  // Written back as the complete model, so a run's config.json stands on its own.
  EXPECT_TRUE(training_config_to_json(c)["model"].is_object());
  try {
    training_config_from_json({{"model", "brushless"}});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("presets: crazyflie, crazyflie_brushless"), std::string::npos) << e.what();
    EXPECT_EQ(e.field, "model");
  }
}

TEST(ModelPresets, BrushlessHoversWhereItsThrustEqualsItsWeight) {
  const QuadrotorModel m = model_preset("crazyflie_brushless");
  const double weight = m.mass * 9.81;
  const double hover = hover_rpm(m);
  EXPECT_NEAR(4 * m.thrust(hover), weight, 1e-12);
  EXPECT_NEAR(hover, 15897, 1);
  // The simulator agrees: at that speed it stays put for 5 s.
  const DynamicsConstants<double> c(m);
  auto s = level_at_origin(hover);
  const double a = m.action_for_rpm(hover);
  const double action[4] = {a, a, a, a};
  for (int t = 0; t < 500; ++t) rk4_step(c, s, action, Disturbance<double>{});
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.position()[i], 0, 1e-9);
    EXPECT_NEAR(s.linear_velocity()[i], 0, 1e-9);
  }
}

TEST(ModelPresets, BrushlessMatchesItsSources) {
  const QuadrotorModel m = model_preset("crazyflie_brushless");
  // The RPM range spans the firmware's per-motor thrust limits (platform_defaults_cf21bl.h).
  EXPECT_NEAR(m.thrust(m.rpm_min), 0.02136, 2e-5);
  EXPECT_NEAR(m.thrust(m.rpm_max), 0.2, 2e-5);
  // Arm 0.050 m from the centre, rotors on the diagonals.
  for (const auto& r : m.rotors) EXPECT_NEAR(r.position.head<2>().norm(), 0.050, 1e-5);
  // Thrust to weight ~1.88 (0.8 N over 0.04338 kg), less than the brushed model's 2.25.
  EXPECT_NEAR(4 * m.thrust(m.rpm_max) / (m.mass * 9.81), 1.88, 0.01);
  // First-order motor, 15.4 1/s: after 0.1 s a step has covered 1 - exp(-1.54) of the way.
  const DynamicsConstants<double> c(m);
  auto s = level_at_origin(m.rpm_min);
  const double top[4] = {1, 1, 1, 1};
  for (int t = 0; t < 10; ++t) rk4_step(c, s, top, Disturbance<double>{});
  EXPECT_NEAR((s.rpm()[0] - m.rpm_min) / (m.rpm_max - m.rpm_min), 1 - std::exp(-0.1 * 15.4), 2e-4);
}

TEST(ModelPresets, HoverActionFollowsTheAirframe) {
  EXPECT_NEAR(hover_action(crazyflie_model()), 0.334, 1e-4);  // the paper's baseline
  EXPECT_NEAR(hover_action(model_preset("crazyflie_brushless")), 0.1957, 1e-4);
  // The default reward centres the action cost on the model's hover: hovering level at the
  // setpoint, still, costs nothing, on either airframe; the paper's fixed 0.334 would
  // charge the Brushless for hovering.
  for (const std::string& name : model_preset_names()) {
    const QuadrotorModel m = model_preset(name);
    for (const bool paper_baseline : {false, true}) {
      MdpConfig c;
      if (paper_baseline) c.reward.action_baseline = {false, 0.334f};
      Environment env(m, c);
      env.reset(level_start(0, 0, 0, m));
      const float a = static_cast<float>(hover_action(m));
      const float action[4] = {a, a, a, a};
      const float r = env.step(action, c.reward.weights.target).reward;
      if (!paper_baseline || name == "crazyflie")
        EXPECT_NEAR(r, c.reward.constant, 1e-6) << name;
      else
        EXPECT_LT(r, c.reward.constant - 0.01) << name;
    }
  }
}
