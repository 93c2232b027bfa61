// The training configurations the project ships: configs/paper.json is the paper's training
// configuration (reference §2-3, the values of the parameter reference); the built-in
// defaults are rotorlab's recipe and differ from it only where MdpConfig::paper() and
// Td3Config::paper() say; configs/on_time.json is the recipe before it trained for the
// late state; configs/tracking.json, configs/randomised.json and configs/sac.json change
// only what the README says, over the on-time recipe they were measured with.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/rl/training_config.hpp"

using rotorlab::TrainingConfig;
using nlohmann::json;

namespace {

const std::string kConfigs = std::string(ROTORLAB_SOURCE_DIR) + "/configs/";

// Dotted paths of the leaves where two configurations differ.
void differences(const json& a, const json& b, const std::string& where, std::set<std::string>& out) {
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : a.items())
      differences(value, b.at(key), where.empty() ? key : where + "." + key, out);
  } else if (a != b) {
    out.insert(where);
  }
}

}  // namespace

TEST(ShippedConfigs, PaperPresetHoldsTheReferenceValues) {
  const TrainingConfig c = rotorlab::load_training_config_file(kConfigs + "paper.json");
  EXPECT_EQ(rotorlab::training_config_to_json(c), rotorlab::training_config_to_json(rotorlab::paper_training_config()));
  const auto& m = c.mdp;
  EXPECT_EQ(m.action_history, 32);
  EXPECT_TRUE(m.curriculum && c.reward_recalculation && m.rotor_delay && m.asymmetric_critic);
  EXPECT_FLOAT_EQ(m.reward.scale, 0.5f);
  EXPECT_FLOAT_EQ(m.reward.constant, 2.0f);
  EXPECT_FLOAT_EQ(m.reward.position_norm_weight, 0.0f);
  EXPECT_FLOAT_EQ(m.position_integral_gain, 0.0f);  // the paper's policy sees p alone
  EXPECT_FLOAT_EQ(m.linear_velocity_limit, 1000.0f);
  EXPECT_FLOAT_EQ(m.position_limit, 0.6f);
  EXPECT_EQ(m.episode_steps, 500);
  EXPECT_EQ(m.short_episode_steps, 0);  // every training episode runs 5 s
  EXPECT_TRUE(m.reward.action_baseline == (rotorlab::ActionBaseline{false, 0.334f}));
  EXPECT_TRUE(m.reward.weights.initial == (rotorlab::RewardWeights{5, 5, 0.01f, 0, 0.01f}));
  EXPECT_TRUE(m.reward.weights.target == (rotorlab::RewardWeights{40, 5, 1, 0, 1}));
  EXPECT_TRUE(m.reward.weights.factor == (rotorlab::RewardWeights{1.2f, 1, 1.4f, 1, 1.4f}));
  EXPECT_EQ(m.reward.weights.interval, 100000);
  const auto& t = c.td3;
  EXPECT_EQ(c.hidden_units, 64);
  EXPECT_EQ(t.batch_size, 256);
  EXPECT_EQ(t.critic_interval, 10);
  EXPECT_EQ(t.actor_interval, 20);
  EXPECT_FLOAT_EQ(t.exploration_noise, 0.1f);
  EXPECT_FLOAT_EQ(t.target_noise, 0.2f);
  EXPECT_FLOAT_EQ(t.target_noise_clip, 0.5f);
  EXPECT_FLOAT_EQ(t.gamma, 0.99f);
  EXPECT_FLOAT_EQ(t.polyak, 0.995f);
  EXPECT_FLOAT_EQ(t.actor_optimizer.learning_rate, 1e-3f);
  EXPECT_FLOAT_EQ(t.critic_optimizer.learning_rate, 1e-3f);
  EXPECT_EQ(t.critic_warmup, 15000);
  EXPECT_EQ(t.actor_warmup, 30000);
  EXPECT_EQ(c.total_steps, 300001);
  EXPECT_FALSE(t.shared_critic_batch);  // the paper's code: a batch per critic
}

// The recipe's changes (README, "Recipes"): reward, termination, exploration, integral
// action, short training episodes, the critics' shared batch, faster learning and target
// averaging, and what a real drone adds (a late state, larger pushes) with what flies it
// (the integral's bound, the position weight held, settling learning rates).
TEST(ShippedConfigs, RecipeDiffersFromThePaperOnlyInItsListedChanges) {
  std::set<std::string> changed;
  differences(rotorlab::training_config_to_json(TrainingConfig{}),
              rotorlab::training_config_to_json(rotorlab::paper_training_config()), "", changed);
  // action_baseline: the recipe centres the action cost on the model's hover action
  // ("hover", 0.33403 for the Crazyflie), the paper on its rounded 0.334.
  EXPECT_EQ(changed, (std::set<std::string>{"mdp.linear_velocity_limit", "mdp.reward.constant",
                                            "mdp.reward.position_norm_weight", "mdp.position_integral_gain",
                                            "mdp.reward.action_baseline", "mdp.short_episode_steps",
                                            "mdp.full_episode_fraction", "td3.exploration_noise",
                                            "td3.shared_critic_batch", "td3.polyak",
                                            "td3.actor_optimizer.learning_rate",
                                            "td3.critic_optimizer.learning_rate", "td3.critic_warmup",
                                            "td3.actor_warmup", "mdp.observation_delay",
                                            "mdp.position_velocity_delay", "mdp.random_observation_delay",
                                            "mdp.disturbance_force", "mdp.position_integral_limit",
                                            "mdp.reward.weights.factor.position",
                                            "td3.learning_rate_decay_start", "td3.final_learning_rate_scale"}));
  // The suite's late conditions (configs/readiness.json) are within what it draws.
  const TrainingConfig recipe;
  EXPECT_EQ(recipe.mdp.observation_delay, 2);
  EXPECT_EQ(recipe.mdp.position_velocity_delay, 5);
  EXPECT_TRUE(recipe.mdp.random_observation_delay);
  // The learning rates fall from 30 % of the run to 2 % of themselves.
  EXPECT_NEAR(recipe.td3.learning_rate_scale(recipe.total_steps, recipe.total_steps), 0.02, 1e-6);
  EXPECT_EQ(recipe.td3.learning_rate_scale(recipe.total_steps * 3 / 10, recipe.total_steps), 1.0);
}

// What the recipe added for a real drone, undone: the recipe the tracking, randomised and
// SAC configurations were measured with (docs/results.md before "Flight readiness",
// session 22), kept so that those results stay reproducible.
static const std::set<std::string> kOnTimeFields = {
    "mdp.observation_delay",         "mdp.position_velocity_delay",        "mdp.random_observation_delay",
    "mdp.disturbance_force",         "mdp.position_integral_limit",        "mdp.reward.weights.factor.position",
    "td3.learning_rate_decay_start", "td3.final_learning_rate_scale"};
static TrainingConfig on_time() { return rotorlab::load_training_config_file(kConfigs + "on_time.json"); }

TEST(ShippedConfigs, OnTimeIsTheRecipeWithoutWhatItAddedForARealDrone) {
  const TrainingConfig c = on_time();
  std::set<std::string> changed;
  differences(rotorlab::training_config_to_json(c), rotorlab::training_config_to_json(TrainingConfig{}), "", changed);
  EXPECT_EQ(changed, kOnTimeFields);
  // Each of them at the paper's value.
  std::set<std::string> from_paper;
  differences(rotorlab::training_config_to_json(c), rotorlab::training_config_to_json(rotorlab::paper_training_config()),
              "", from_paper);
  for (const std::string& field : kOnTimeFields) EXPECT_EQ(from_paper.count(field), 0u) << field;
}

TEST(ShippedConfigs, SacIsTheOnTimeRecipesMdpTrainedBySac) {
  const TrainingConfig c = rotorlab::load_training_config_file(kConfigs + "sac.json");
  std::set<std::string> changed;
  differences(rotorlab::training_config_to_json(c), rotorlab::training_config_to_json(on_time()), "", changed);
  EXPECT_EQ(changed, (std::set<std::string>{"algorithm", "activation"}));
  EXPECT_EQ(c.algorithm, rotorlab::Algorithm::sac);
}

// The paper's tracking choice (no exploration-noise decay), stronger disturbances (a steady
// force of up to 0.3 of the weight per axis, what a reference's acceleration looks like
// from the drone), starts within 1.5 m/s per axis (a figure eight at 3.5 s drives the
// drone to 2 m/s off its reference's velocity) and a fifth of the episodes in full
// (docs/results.md, "Tracking at 3.5 s: wider velocity starts"); it keeps the learning
// rates, Polyak factor and warm-up it was measured with, the recipe's before "Time to a
// flying policy".
TEST(ShippedConfigs, TrackingIsTheRecipeForFasterFlight) {
  const TrainingConfig c = rotorlab::load_training_config_file(kConfigs + "tracking.json");
  std::set<std::string> changed;
  differences(rotorlab::training_config_to_json(c), rotorlab::training_config_to_json(on_time()), "", changed);
  EXPECT_EQ(changed, (std::set<std::string>{"td3.exploration_noise_decay", "mdp.disturbance_force",
                                            "mdp.disturbance_distribution", "mdp.initial_linear_velocity",
                                            "mdp.full_episode_fraction", "td3.polyak",
                                            "td3.actor_optimizer.learning_rate",
                                            "td3.critic_optimizer.learning_rate", "td3.critic_warmup",
                                            "td3.actor_warmup"}));
  EXPECT_FLOAT_EQ(c.td3.polyak, 0.995f);
  EXPECT_FALSE(c.td3.exploration_noise_decay);
  EXPECT_FLOAT_EQ(c.mdp.disturbance_force, 0.3f);
  EXPECT_EQ(c.mdp.disturbance_distribution, rotorlab::DisturbanceDistribution::uniform);
  EXPECT_FLOAT_EQ(c.mdp.initial_linear_velocity, 1.5f);
  EXPECT_FLOAT_EQ(c.mdp.full_episode_fraction, 0.2f);
}

TEST(ShippedConfigs, RandomisedIsTheOnTimeRecipeWithEveryParameterDrawnWithin20Percent) {
  const TrainingConfig c = rotorlab::load_training_config_file(kConfigs + "randomised.json");
  std::set<std::string> changed;
  differences(rotorlab::training_config_to_json(c), rotorlab::training_config_to_json(on_time()), "", changed);
  EXPECT_EQ(changed, (std::set<std::string>{"mdp.randomisation.mass", "mdp.randomisation.inertia",
                                            "mdp.randomisation.thrust_curve", "mdp.randomisation.torque_constant",
                                            "mdp.randomisation.motor_time_constant",
                                            "mdp.randomisation.rotor_position"}));
  EXPECT_FLOAT_EQ(c.mdp.randomisation.mass, 0.2f);
  EXPECT_TRUE(c.mdp.critic_sees_model());
}

TEST(ShippedConfigs, TheTrackingRecipeCompiledInIsTheShippedFile) {
  const TrainingConfig shipped = rotorlab::load_training_config_file(kConfigs + "tracking.json");
  EXPECT_EQ(rotorlab::training_config_to_json(rotorlab::tracking_training_config()),
            rotorlab::training_config_to_json(shipped));
  EXPECT_NE(rotorlab::training_config_to_json(shipped), rotorlab::training_config_to_json(TrainingConfig{}));
}
