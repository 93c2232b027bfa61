// TD3 as a whole: determinism, checkpoints that resume bit for bit, the exported header,
// and a short run that must learn (bad checkpoint files: checkpoint_format_test.cpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "core/mdp/reward.hpp"
#include "core/rl/checkpoint.hpp"
#include "core/rl/evaluation.hpp"
#include "core/rl/policy_export.hpp"
#include "core/mdp/mdp_for_model.hpp"
#include "core/rl/td3.hpp"
#include "core/sim/model_presets.hpp"

#include "tests/nn_test_support.hpp"

using namespace rotorlab;

namespace {

// A small, fast configuration: the whole algorithm, shorter schedules.
TrainingConfig small_config(uint64_t seed) {
  TrainingConfig c;
  c.total_steps = 6000;
  c.td3.critic_warmup = 1000;
  c.td3.actor_warmup = 2000;
  c.td3.batch_size = 64;
  c.seed = seed;
  return c;
}

using nn::test::parameters;

// A loaded checkpoint of a TD3 run is a Td3 (make_trainer's choice for the configuration).
const Td3& as_td3(const Trainer& trainer) { return dynamic_cast<const Td3&>(trainer); }

}  // namespace

TEST(Td3, SameSeedSameRunParallelOrNot) {
  TrainingConfig c = small_config(7);
  Td3 a(c), b(c);
  c.threads = 1;
  Td3 serial(c);
  a.run(6000);
  b.run(6000);
  serial.run(6000);
  EXPECT_EQ(parameters(a.actor()), parameters(b.actor()));
  EXPECT_EQ(parameters(a.actor()), parameters(serial.actor()));
  Td3 other(small_config(8));
  other.run(6000);
  EXPECT_NE(parameters(a.actor()), parameters(other.actor()));
}

// The run's achieved GFLOP/s divide this count: the updates the schedule takes, each the
// products of TD3's update written out from the network shapes.
TEST(Td3, CountsTheUpdatesItRanAndTheirArithmetic) {
  for (const bool shared : {true, false}) {
    TrainingConfig c = small_config(3);  // 6000 steps, critics from 1000, actor from 2000
    c.td3.shared_critic_batch = shared;
    Td3 td3(c);
    td3.run(6000);
    const TrainingWork& w = td3.work();
    EXPECT_EQ(w.actions, 6000);
    EXPECT_EQ(w.critic_updates, (6000 - 1000) / 10 + 1);
    EXPECT_EQ(w.actor_updates, (6000 - 2000) / 20 + 1);

    const double h = c.hidden_units, b = c.td3.batch_size;
    const double actor_in = c.mdp.actor_observation_dim();
    const double critic_in = c.mdp.critic_observation_dim() + 4;
    const auto forward = [&](double in, double out, double n) { return 2 * n * (in * h + h * h + h * out); };
    // Targets of one batch: the target action and both target critics; shared, one
    // batch per update, else one per critic.
    const double targets = (shared ? 1 : 2) * (forward(actor_in, 4, b) + 2 * forward(critic_in, 1, b));
    // Per critic: its forward, its weight gradients and the input gradients of its upper
    // two layers.
    const double learn = forward(critic_in, 1, b) + forward(critic_in, 1, b) + 2 * b * (h * h + h * 1);
    // Per half batch: actor forward, critic forward, the critic's gradient down to its 4
    // action inputs, the actor's weight gradients and upper input gradients.
    const double n = b / 2;
    const double actor = forward(actor_in, 4, n) + forward(critic_in, 1, n) + 2 * n * (h * 1 + h * h + 4 * h) +
                         forward(actor_in, 4, n) + 2 * n * (h * h + h * 4);
    const double expected = w.actions * forward(actor_in, 4, 1) + w.critic_updates * (targets + 2 * learn) +
                            w.actor_updates * 2 * actor;
    EXPECT_NEAR(w.flops, expected, 1e-9 * expected) << (shared ? "shared batch" : "a batch per critic");
  }
}

TEST(Td3, CurriculumAdvancesAndRewardsAreRecalculated) {
  TrainingConfig c = small_config(1);
  c.mdp.reward.weights.interval = 2000;
  const MdpConfig mdp = resolved_for_model(c.mdp, c.model);  // as the environment uses it
  Td3 td3(c);
  td3.run(1999);
  EXPECT_EQ(td3.curriculum().weights(), mdp.reward.weights.initial);
  td3.run(1);
  EXPECT_FLOAT_EQ(td3.curriculum().weights().linear_velocity,
                  mdp.reward.weights.initial.linear_velocity * mdp.reward.weights.factor.linear_velocity);
  // Every stored reward now uses the new weights.
  const ReplayBuffer& buffer = td3.replay_buffer();
  for (int64_t i = 0; i < buffer.size(); ++i) {
    if (buffer.kind(i) != RecordKind::transition) continue;
    ASSERT_FLOAT_EQ(buffer.reward(i), reward_from_observation(td3.curriculum().weights(), mdp, buffer.privileged(i),
                                                              buffer.action(i)));
  }
}

TEST(Checkpoint, ResumesBitForBitWithTheEpisodesDrawnModelAndLateObservations) {
  // Randomisation and late observations: the checkpoint keeps the model drawn for the
  // episode it stops in and the instants the late observation still has to show.
  TrainingConfig c = small_config(4);
  c.model = model_preset("crazyflie_brushless");
  c.mdp.randomisation = {0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, true};
  c.mdp.observation_delay = 2;
  c.mdp.position_velocity_delay = 3;
  for (const bool random_delay : {false, true}) {  // and the delays each episode drew
    c.mdp.random_observation_delay = random_delay;
    Td3 straight(c);
    straight.run(6000);
    Td3 first(c);
    first.run(3500);
    const std::string path = testing::TempDir() + "/checkpoint_randomised_" + std::to_string(::getpid());
    save_checkpoint(first, path);
    auto resumed = load_checkpoint(path);
    resumed->run(2500);
    EXPECT_EQ(parameters(as_td3(*resumed).actor()), parameters(straight.actor())) << random_delay;
    EXPECT_EQ(parameters(as_td3(*resumed).actor_target()), parameters(straight.actor_target())) << random_delay;
    std::remove(path.c_str());
  }
}

TEST(Checkpoint, ResumesBitForBit) {
  const TrainingConfig c = small_config(3);
  Td3 straight(c);
  straight.run(6000);

  Td3 first(c);
  first.run(3500);  // mid-episode, buffer half full, critics training, actor not long
  const std::string path = testing::TempDir() + "/checkpoint_" + std::to_string(::getpid());
  save_checkpoint(first, path);
  auto resumed = load_checkpoint(path);
  EXPECT_EQ(resumed->step(), 3500);
  resumed->run(2500);
  EXPECT_EQ(parameters(as_td3(*resumed).actor()), parameters(straight.actor()));
  EXPECT_EQ(parameters(as_td3(*resumed).actor_target()), parameters(straight.actor_target()));
  const auto e1 = evaluate_policy(straight.policy(), straight.model(), straight.mdp(), 32, 5);
  const auto e2 = evaluate_policy(resumed->policy(), resumed->model(), resumed->mdp(), 32, 5);
  EXPECT_EQ(e1.length_mean, e2.length_mean);
  EXPECT_EQ(e1.return_mean, e2.return_mean);
  std::remove(path.c_str());
}

TEST(Checkpoint, KeepsConfiguration) {
  TrainingConfig c = small_config(11);
  c.total_steps = 3000;
  c.mdp.action_history = 8;
  c.mdp.rotor_delay = false;
  Td3 td3(c);
  td3.run(1200);
  const auto loaded = checkpoint_from_bytes(checkpoint_bytes(td3));
  EXPECT_EQ(loaded->mdp().action_history, 8);
  EXPECT_FALSE(loaded->mdp().rotor_delay);
  EXPECT_EQ(loaded->seed(), 11u);
  EXPECT_EQ(loaded->config().total_steps, 3000);
  EXPECT_EQ(parameters(as_td3(*loaded).actor()), parameters(td3.actor()));
  EXPECT_TRUE(loaded->config().td3.deploy_polyak_actor);
}

TEST(Td3, DeploysThePolyakAverageOfTheActorUnlessToldNot) {
  // The deployed policy is the target actor (Polyak average); the online actor is what
  // explores and trains. The choice changes what is flown, not how training goes.
  TrainingConfig c = small_config(6);
  c.total_steps = 3000;
  Td3 polyak(c);
  c.td3.deploy_polyak_actor = false;
  Td3 online(c);
  polyak.run(3000);
  online.run(3000);
  EXPECT_EQ(parameters(polyak.actor()), parameters(online.actor()));
  EXPECT_EQ(parameters(polyak.policy()), parameters(polyak.actor_target()));
  EXPECT_NE(parameters(polyak.policy()), parameters(polyak.actor()));
  EXPECT_EQ(parameters(online.policy()), parameters(online.actor()));
  // act() flies the deployed network.
  const int dim = polyak.mdp().actor_observation_dim();
  float from_act[4];
  polyak.act(polyak.observation().data(), 1, from_act);
  nn::MlpWorkspace<float> ws(polyak.policy(), 1);
  const auto direct = polyak.policy().forward(Eigen::Map<const Eigen::MatrixXf>(polyak.observation().data(), dim, 1), ws);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(from_act[i], direct(i, 0));
}

TEST(Td3Config, LearningRatesFallLinearlyFromTheDecayStartToTheFinalScale) {
  Td3Config c = Td3Config::paper();
  EXPECT_EQ(c.learning_rate_scale(300000, 300000), 1.0);  // the paper's: constant rates
  c.learning_rate_decay_start = 0.5f;
  c.final_learning_rate_scale = 0.2f;
  EXPECT_EQ(c.learning_rate_scale(0, 1000), 1.0);
  EXPECT_EQ(c.learning_rate_scale(500, 1000), 1.0);
  EXPECT_NEAR(c.learning_rate_scale(750, 1000), 0.6, 1e-6);
  EXPECT_NEAR(c.learning_rate_scale(1000, 1000), 0.2, 1e-6);
}

TEST(Td3, LearningRateDecayChangesOnlyTheUpdatesAfterItsStart) {
  TrainingConfig c = small_config(8);
  c.total_steps = 4000;
  c.td3.learning_rate_decay_start = 1.0f;  // constant rates
  c.td3.final_learning_rate_scale = 1.0f;
  Td3 constant(c);
  c.td3.learning_rate_decay_start = 0.75f;
  c.td3.final_learning_rate_scale = 0.0f;
  Td3 decaying(c);
  constant.run(3000);
  decaying.run(3000);
  EXPECT_EQ(parameters(constant.actor()), parameters(decaying.actor()));
  constant.run(1000);
  decaying.run(1000);
  EXPECT_NE(parameters(constant.actor()), parameters(decaying.actor()));
}

TEST(PolicyExport, HeaderCompilesAsC99AndReproducesTheTrainer) {
  Td3 td3(small_config(2));
  td3.run(3000);
  const std::string dir = testing::TempDir() + "/export_" + std::to_string(::getpid());
  std::system(("mkdir -p " + dir).c_str());
  std::ofstream(dir + "/rotorlab_policy.h") << export_policy_header(td3);
  // A C99 program that reads observations and prints the header's actions.
  std::ofstream(dir + "/main.c") << R"(#include <stdio.h>
#include "rotorlab_policy.h"
int main(void) {
  float obs[ROTORLAB_POLICY_OBS_DIM], action[ROTORLAB_POLICY_ACTION_DIM];
  for (;;) {
    for (int i = 0; i < ROTORLAB_POLICY_OBS_DIM; ++i)
      if (scanf("%f", &obs[i]) != 1) return 0;
    rotorlab_policy_eval(obs, action);
    for (int i = 0; i < ROTORLAB_POLICY_ACTION_DIM; ++i) printf("%.9g\n", action[i]);
  }
}
)";
  ASSERT_EQ(std::system(("cc -std=c99 -Wall -Wextra -Werror -O2 -o " + dir + "/policy " + dir + "/main.c -lm").c_str()), 0);
  Rng rng(4);
  const int n = 50, dim = td3.mdp().actor_observation_dim();
  std::vector<float> obs(static_cast<size_t>(n) * dim), expected(4 * n);
  for (float& x : obs) x = rng.uniform(-1.5f, 1.5f);
  td3.act(obs.data(), n, expected.data());
  {
    std::ofstream in(dir + "/obs.txt");
    in.precision(9);
    for (float x : obs) in << x << "\n";
  }
  FILE* pipe = popen((dir + "/policy < " + dir + "/obs.txt").c_str(), "r");
  for (int k = 0; k < 4 * n; ++k) {
    float a;
    ASSERT_EQ(fscanf(pipe, "%f", &a), 1);
    ASSERT_NEAR(a, expected[k], 1e-5f) << k;
  }
  pclose(pipe);
}

TEST(Td3, ShortRunLearnsToStayUpLonger) {
  // 150k steps of the paper's configuration: the episode length must clearly improve
  // on the untrained policy (about 40 steps: it falls out of the box). Deterministic
  // for a given build but not across compilers and vector units (71-121 steps seen at
  // 150k), hence the margin; a broken gradient, target or buffer stays near 40.
  TrainingConfig c;
  c.total_steps = 150000;
  const MdpConfig& mdp = c.mdp;
  Td3 td3(c);
  const double before = evaluate_policy(td3.policy(), td3.model(), mdp, 128, 3).length_mean;
  td3.run(150000);
  const double after = evaluate_policy(td3.policy(), td3.model(), mdp, 128, 3).length_mean;
  std::printf("episode length: %.1f untrained, %.1f after 150k steps\n", before, after);
  EXPECT_GT(after, 1.5 * before);
}
