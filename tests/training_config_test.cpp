// Every field of the training configuration survives JSON: a field the reader or
// writer forgot would silently reset to its default on `--resume`, in a checkpoint and
// in a sweep.
#include <gtest/gtest.h>

#include "core/rl/training_config.hpp"

namespace rotorlab {
namespace {

// Each field with a valid value other than its default. The lists name the fields
// themselves (not through the JSON visitor), so a field missing there fails below.
#define ROTORLAB_MDP_FIELDS(X)                                                      \
  X(observation_noise, false)                                                       \
  X(disturbances, false)                                                            \
  X(asymmetric_critic, false)                                                       \
  X(action_history, 7)                                                              \
  X(curriculum, false)                                                              \
  X(rotor_delay, false)                                                             \
  X(guidance, 0.3f)                                                                 \
  X(initial_position, 0.25f)                                                        \
  X(initial_max_angle, 1.25f)                                                       \
  X(initial_linear_velocity, 1.5f)                                                  \
  X(initial_angular_velocity, 2.5f)                                                 \
  X(noise_position, 0.003f)                                                         \
  X(noise_orientation, 0.004f)                                                      \
  X(noise_linear_velocity, 0.005f)                                                  \
  X(noise_angular_velocity, 0.006f)                                                 \
  X(disturbance_distribution, DisturbanceDistribution::uniform)                     \
  X(disturbance_force, 0.07f)                                                       \
  X(disturbance_torque, 0.0003f)                                                    \
  X(observation_delay, 3)                                                           \
  X(position_velocity_delay, 4)                                                     \
  X(random_observation_delay, false)                                                \
  X(steady_push.x, 0.1f)                                                            \
  X(steady_push.y, -0.2f)                                                           \
  X(steady_push.z, 0.05f)                                                           \
  X(thrust_sag, 0.1f)                                                               \
  X(position_limit, 0.9f)                                                           \
  X(linear_velocity_limit, 3.0f)                                                    \
  X(angular_velocity_limit, 30.0f)                                                  \
  X(episode_steps, 321)                                                             \
  X(short_episode_steps, 40)                                                        \
  X(full_episode_fraction, 0.2f)                                                    \
  X(reward.scale, 0.75f)                                                            \
  X(reward.constant, 1.5f)                                                          \
  X(reward.action_baseline, (ActionBaseline{false, 0.25f}))                         \
  X(reward.position_norm_weight, 0.5f)                                              \
  X(reward.weights.initial, (RewardWeights{1.5f, 2.5f, 0.5f, 0.25f, 0.125f}))       \
  X(reward.weights.target, (RewardWeights{30.0f, 6.0f, 2.0f, 0.5f, 3.0f}))          \
  X(reward.weights.factor, (RewardWeights{1.1f, 1.3f, 1.5f, 1.7f, 1.9f}))           \
  X(reward.weights.interval, 50000)                                                 \
  X(randomisation.mass, 0.1f)                                                       \
  X(randomisation.inertia, 0.2f)                                                    \
  X(randomisation.thrust_curve, 0.05f)                                              \
  X(randomisation.torque_constant, 0.15f)                                           \
  X(randomisation.motor_time_constant, 0.3f)                                        \
  X(randomisation.rotor_position, 0.04f)                                            \
  X(randomisation.privileged, false)                                                \
  X(position_integral_gain, 0.75f)                                                  \
  X(position_integral_limit, 0.2f)

#define ROTORLAB_RUN_FIELDS(X)                     \
  X(algorithm, Algorithm::sac)                     \
  X(total_steps, 98765)                            \
  X(hidden_units, 48)                              \
  X(activation, nn::Activation::tanh)              \
  X(threads, 1)                                    \
  X(reward_recalculation, false)

#define ROTORLAB_SAC_FIELDS(X)                     \
  X(actor_optimizer.learning_rate, 4e-4)           \
  X(critic_optimizer.beta1, 0.7)                   \
  X(temperature_optimizer.learning_rate, 2e-4)     \
  X(batch_size, 96)                                \
  X(gamma, 0.95f)                                  \
  X(polyak, 0.9f)                                  \
  X(critic_interval, 3)                            \
  X(actor_interval, 7)                             \
  X(critic_warmup, 321)                            \
  X(actor_warmup, 654)                             \
  X(initial_temperature, 0.3f)                     \
  X(learn_temperature, false)                      \
  X(target_entropy, -2.0f)                         \
  X(log_std_min, -4.0f)                            \
  X(log_std_max, 1.0f)

#define ROTORLAB_TD3_FIELDS(X)                     \
  X(actor_optimizer.learning_rate, 3e-4)           \
  X(actor_optimizer.beta1, 0.8)                    \
  X(actor_optimizer.beta2, 0.99)                   \
  X(actor_optimizer.epsilon, 1e-6)                 \
  X(actor_optimizer.weight_decay, 2e-4)            \
  X(critic_optimizer.learning_rate, 5e-4)          \
  X(critic_optimizer.beta1, 0.85)                  \
  X(critic_optimizer.beta2, 0.995)                 \
  X(critic_optimizer.epsilon, 1e-7)                \
  X(critic_optimizer.weight_decay, 3e-4)           \
  X(batch_size, 128)                               \
  X(gamma, 0.97f)                                  \
  X(polyak, 0.99f)                                 \
  X(critic_interval, 5)                            \
  X(actor_interval, 15)                            \
  X(target_noise, 0.3f)                            \
  X(target_noise_clip, 0.4f)                       \
  X(exploration_noise, 0.6f)                       \
  X(exploration_noise_decay, false)                \
  X(exploration_decay, 0.8f)                       \
  X(exploration_decay_start, 123456)               \
  X(exploration_decay_interval, 7890)              \
  X(learning_rate_decay_start, 0.6f)               \
  X(final_learning_rate_scale, 0.2f)               \
  X(critic_warmup, 1111)                           \
  X(actor_warmup, 2222)                            \
  X(shared_critic_batch, false)                    \
  X(deploy_polyak_actor, false)

TrainingConfig every_field_changed() {
  TrainingConfig c;
  c.seed = 424242;
  c.model.mass = 0.031;
  c.model.name = "heavier";
#define ROTORLAB_SET_MDP(field, value) c.mdp.field = value;
#define ROTORLAB_SET_TD3(field, value) c.td3.field = value;
#define ROTORLAB_SET_SAC(field, value) c.sac.field = value;
#define ROTORLAB_SET_RUN(field, value) c.field = value;
  ROTORLAB_MDP_FIELDS(ROTORLAB_SET_MDP)
  ROTORLAB_TD3_FIELDS(ROTORLAB_SET_TD3)
  ROTORLAB_SAC_FIELDS(ROTORLAB_SET_SAC)
  ROTORLAB_RUN_FIELDS(ROTORLAB_SET_RUN)
#undef ROTORLAB_SET_RUN
#undef ROTORLAB_SET_SAC
#undef ROTORLAB_SET_TD3
#undef ROTORLAB_SET_MDP
  return c;
}

TEST(TrainingConfig, EveryFieldSurvivesJson) {
  const TrainingConfig defaults, c = every_field_changed();
  const TrainingConfig back = training_config_from_json(nlohmann::json::parse(training_config_to_json(c).dump()));
  EXPECT_EQ(back.seed, c.seed);
  EXPECT_EQ(back.model.mass, c.model.mass);
  EXPECT_EQ(back.model.name, c.model.name);
  // Each field differs from its default in c and comes back from JSON as it was.
#define ROTORLAB_CHECK(member, name)                                  \
  EXPECT_FALSE(defaults.member == c.member) << name " is its default here"; \
  EXPECT_TRUE(back.member == c.member) << name " did not survive JSON";
#define ROTORLAB_CHECK_MDP(field, value) ROTORLAB_CHECK(mdp.field, "mdp." #field)
#define ROTORLAB_CHECK_TD3(field, value) ROTORLAB_CHECK(td3.field, "td3." #field)
#define ROTORLAB_CHECK_SAC(field, value) ROTORLAB_CHECK(sac.field, "sac." #field)
#define ROTORLAB_CHECK_RUN(field, value) ROTORLAB_CHECK(field, #field)
  ROTORLAB_MDP_FIELDS(ROTORLAB_CHECK_MDP)
  ROTORLAB_TD3_FIELDS(ROTORLAB_CHECK_TD3)
  ROTORLAB_SAC_FIELDS(ROTORLAB_CHECK_SAC)
  ROTORLAB_RUN_FIELDS(ROTORLAB_CHECK_RUN)
#undef ROTORLAB_CHECK_RUN
#undef ROTORLAB_CHECK_SAC
#undef ROTORLAB_CHECK_TD3
#undef ROTORLAB_CHECK_MDP
#undef ROTORLAB_CHECK
}

TEST(TrainingConfig, FilesOfTheEarlierLayoutsReadAsTheyMeant) {
  // Before the run-wide settings moved to the top level, "td3" held them, and "mdp" the
  // two training switches and the reward's settings loose; such config files, sweep
  // overrides and checkpoints' configurations read as they meant.
  nlohmann::json old = training_config_to_json(every_field_changed());
  for (const char* key : {"total_steps", "hidden_units", "activation"}) {
    old["td3"][key] = old[key];
    old.erase(key);
  }
  old.erase("threads");
  old["mdp"]["reward_recalculation"] = old["reward_recalculation"];
  old.erase("reward_recalculation");
  for (const auto& [from, to] : {std::pair<const char*, const char*>{"scale", "reward_scale"}, {"constant", "reward_constant"},
                                 {"action_baseline", "action_baseline"}, {"position_norm_weight", "position_norm_weight"},
                                 {"weights", "reward_weights"}})
    old["mdp"][to] = old["mdp"]["reward"][from];
  old["mdp"].erase("reward");
  old["mdp"]["exploration_noise_decay"] = old["td3"]["exploration_noise_decay"];
  old["td3"].erase("exploration_noise_decay");
  old["td3"]["parallel_critics"] = false;
  EXPECT_EQ(training_config_to_json(training_config_from_json(old)), training_config_to_json(every_field_changed()));
  old["td3"]["parallel_critics"] = true;
  EXPECT_EQ(training_config_from_json(old).threads, 2);
  // As overrides on top of a configuration.
  const TrainingConfig c = with_overrides(TrainingConfig{}, {{"td3", {{"total_steps", 1234}, {"batch_size", 64}}}});
  EXPECT_EQ(c.total_steps, 1234);
  EXPECT_EQ(c.td3.batch_size, 64);
  EXPECT_FALSE(with_overrides(TrainingConfig{}, {{"mdp", {{"exploration_noise_decay", false}}}}).td3.exploration_noise_decay);
  // Both places at once is ambiguous, and refused naming the old one.
  old["hidden_units"] = 32;
  try {
    training_config_from_json(old);
    FAIL() << "hidden_units given twice was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field, "td3.hidden_units") << e.what();
  }
}

TEST(TrainingConfig, SavedRunsWithoutLaterFieldsReadAsTheyTrained) {
  // A run written before the |p| reward and integral action existed trained without them:
  // its file must not pick up today's defaults (which would change its policy's inputs).
  nlohmann::json old = training_config_to_json(TrainingConfig{});
  old["mdp"]["reward"].erase("position_norm_weight");
  old["mdp"].erase("position_integral_gain");
  old["mdp"].erase("short_episode_steps");  // and before short training episodes
  // and before late observations and the learning-rate decay
  for (const char* added : {"observation_delay", "position_velocity_delay", "random_observation_delay"})
    old["mdp"].erase(added);
  old["td3"].erase("learning_rate_decay_start");
  old["td3"].erase("final_learning_rate_scale");
  const TrainingConfig saved = saved_training_config_from_json(old);
  EXPECT_EQ(saved.mdp.reward.position_norm_weight, 0.0f);
  EXPECT_EQ(saved.mdp.position_integral_gain, 0.0f);
  EXPECT_EQ(saved.mdp.short_episode_steps, 0);
  EXPECT_EQ(saved.mdp.largest_observation_delay(), 0);
  EXPECT_FALSE(saved.mdp.random_observation_delay);
  EXPECT_EQ(saved.td3.learning_rate_scale(saved.total_steps, saved.total_steps), 1.0);
  // A configuration a user writes starts from the defaults instead.
  const TrainingConfig written = training_config_from_json(old);
  EXPECT_EQ(written.mdp.reward.position_norm_weight, MdpConfig{}.reward.position_norm_weight);
  EXPECT_EQ(written.mdp.position_integral_gain, MdpConfig{}.position_integral_gain);
  // A saved file that names them keeps its values.
  old["mdp"]["position_integral_gain"] = 0.4;
  EXPECT_FLOAT_EQ(saved_training_config_from_json(old).mdp.position_integral_gain, 0.4f);
}

TEST(TrainingConfig, WritesEveryFieldItReads) {
  // The JSON holds one value per listed field (plus the whole model and the seed), so a
  // field the writer has but the lists above lack is caught too.
  const nlohmann::json j = training_config_to_json(TrainingConfig{});
  const auto leaves = [](const nlohmann::json& object) {
    int n = 0;
    for (const auto& item : object.items()) n += item.value().is_object() ? 0 : 1;
    return n;
  };
  int mdp = 0, td3 = 0;
#define ROTORLAB_COUNT(field, value) ++mdp;
  ROTORLAB_MDP_FIELDS(ROTORLAB_COUNT)
#undef ROTORLAB_COUNT
#define ROTORLAB_COUNT(field, value) ++td3;
  ROTORLAB_TD3_FIELDS(ROTORLAB_COUNT)
#undef ROTORLAB_COUNT
  // Nested objects: reward has its scale, constant, baseline and |p| weight, and weights
  // with initial/target/factor (5 weights each) and interval; randomisation its spreads;
  // the steady push its three axes;
  // each optimiser has 5 values.
  const auto& w = j["mdp"]["reward"]["weights"];
  EXPECT_EQ(leaves(j["mdp"]) + leaves(j["mdp"]["reward"]) + 3 + leaves(w) + leaves(j["mdp"]["randomisation"]) +
                leaves(j["mdp"]["steady_push"]),
            mdp);
  EXPECT_EQ(leaves(w["initial"]), 5);
  EXPECT_EQ(leaves(j["td3"]) + leaves(j["td3"]["actor_optimizer"]) + leaves(j["td3"]["critic_optimizer"]), td3);
}

TEST(TrainingConfig, RefusesALearningRateScheduleOutsideTheRun) {
  // Both are fractions (of the run, of the learning rate): outside [0, 1] a schedule
  // would start after the run's end or raise the rate, so the file is refused by field.
  for (const char* field : {"learning_rate_decay_start", "final_learning_rate_scale"}) {
    try {
      training_config_from_json({{"td3", {{field, 1.5}}}});
      ADD_FAILURE() << field << " = 1.5 was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("td3.") + field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("must be in [0, 1]"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace rotorlab
