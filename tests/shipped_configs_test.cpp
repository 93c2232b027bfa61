// The training configurations the project ships (configs/) load, and each differs from
// the reference defaults in exactly the fields the README says it changes.
#include <gtest/gtest.h>

#include <string>

#include "core/rl/training_config.hpp"

namespace {

const std::string kConfigs = std::string(ROTORLAB_SOURCE_DIR) + "/configs/";

}  // namespace

TEST(ShippedConfigs, TrackingChangesOnlyNoiseDecayAndTheVelocityLimit) {
  rotorlab::TrainingConfig c = rotorlab::load_training_config_file(kConfigs + "tracking.json");
  EXPECT_FALSE(c.mdp.exploration_noise_decay);  // the paper's tracking configuration
  EXPECT_FLOAT_EQ(c.mdp.linear_velocity_limit, 2.0f);  // episodes end when the drone is this fast: a fall
  const rotorlab::TrainingConfig defaults;
  c.mdp.exploration_noise_decay = defaults.mdp.exploration_noise_decay;
  c.mdp.linear_velocity_limit = defaults.mdp.linear_velocity_limit;
  EXPECT_EQ(rotorlab::training_config_to_json(c), rotorlab::training_config_to_json(defaults));
}
