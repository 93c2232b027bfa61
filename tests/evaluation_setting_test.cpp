// What a policy is evaluated under: its training configuration with overrides, never a
// different observation.
#include <gtest/gtest.h>

#include "core/rl/training_config.hpp"

using namespace rotorlab;

TEST(EvaluationSetting, OverridesApplyOnTopOfTheTrainingConfiguration) {
  TrainingConfig trained;
  trained.mdp.rotor_delay = false;
  trained.mdp.action_history = 0;
  const auto same = evaluation_setting(trained, nlohmann::json::object());
  EXPECT_FALSE(same.mdp.rotor_delay);
  const auto physical = evaluation_setting(trained, {{"mdp", {{"rotor_delay", true}}}});
  EXPECT_TRUE(physical.mdp.rotor_delay);
  EXPECT_EQ(physical.mdp.action_history, 0);  // the rest stays as trained
  EXPECT_EQ(physical.model.mass, trained.model.mass);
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
