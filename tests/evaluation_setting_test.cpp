// What a policy is evaluated under: its training configuration under the paper's
// conditions, with overrides on top, never a different observation.
#include <gtest/gtest.h>

#include "core/rl/training_config.hpp"

using namespace rotorlab;

TEST(EvaluationSetting, PoliciesAreJudgedUnderThePapersConditionsWhateverTheyTrainedWith) {
  TrainingConfig trained;
  trained.mdp.rotor_delay = false;
  trained.mdp.observation_noise = false;
  trained.mdp.linear_velocity_limit = 2;
  trained.mdp.initial_max_angle = 0.5f;
  trained.mdp.position_limit = 2;
  trained.mdp.action_history = 0;
  trained.mdp.reward.position_norm_weight = 3;
  const auto judged = evaluation_setting(trained, nlohmann::json::object());
  const MdpConfig paper = MdpConfig::paper();
  EXPECT_TRUE(judged.mdp.rotor_delay);
  EXPECT_TRUE(judged.mdp.observation_noise);
  EXPECT_EQ(judged.mdp.linear_velocity_limit, paper.linear_velocity_limit);
  EXPECT_EQ(judged.mdp.initial_max_angle, paper.initial_max_angle);
  EXPECT_EQ(judged.mdp.position_limit, 0.6f);
  // The policy's observation and the reward stay as trained.
  EXPECT_EQ(judged.mdp.action_history, 0);
  EXPECT_EQ(judged.mdp.reward.position_norm_weight, 3);
  EXPECT_EQ(judged.model.mass, trained.model.mass);
}

TEST(EvaluationSetting, OverridesApplyOnTopOfThePapersConditions) {
  TrainingConfig trained;
  trained.mdp.action_history = 0;
  const auto own = evaluation_setting(trained, {{"mdp", {{"rotor_delay", false}}}});
  EXPECT_FALSE(own.mdp.rotor_delay);
  EXPECT_EQ(own.mdp.action_history, 0);
}

TEST(EvaluationSetting, RejectsChangesThePolicyCannotTake) {
  const TrainingConfig trained;
  try {
    evaluation_setting(trained, {{"mdp", {{"action_history", 4}}}});
    FAIL() << "a different observation was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "mdp.action_history");
  }
  EXPECT_THROW(evaluation_setting(trained, {{"td3", {{"batch_size", 4}}}}), ConfigError);
  try {
    evaluation_setting(trained, {{"mdp", {{"rotor_dealy", true}}}});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "mdp.rotor_dealy");
  }
}
