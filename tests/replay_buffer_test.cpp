// The compact replay buffer: rebuilt observations equal what the environment produced,
// reward recalculation equals recomputing from scratch, sampling covers the buffer.
#include <gtest/gtest.h>

#include <vector>

#include "core/mdp/environment.hpp"
#include "core/mdp/mdp_for_model.hpp"
#include "core/mdp/observation.hpp"
#include "core/mdp/reward.hpp"
#include "core/rl/replay_buffer.hpp"

using namespace rotorlab;

namespace {

struct Recorded {
  std::vector<std::vector<float>> observations;  // actor observation of each record
  std::vector<std::vector<float>> critic;        // the environment's critic observation of each record
  std::vector<std::vector<float>> states;        // noise-free 18 values of each record
};

// Runs episodes with random actions into the buffer the way Td3 does, recording the
// environment's own observations alongside.
Recorded fill(ReplayBuffer& buffer, const MdpConfig& c, int steps, const RewardWeights& w, uint64_t seed) {
  Environment env(crazyflie_model(), c);
  Rng rng(seed), actions(seed + 1);
  Recorded rec;
  std::vector<float> obs(c.actor_observation_dim()), critic(c.critic_observation_dim()),
      privileged(c.privileged_observation_dim());
  const auto record = [&] {
    env.observe(obs.data(), critic.data(), rng);
    env.write_privileged(privileged.data());  // the noise-free values the buffer stores
    rec.observations.push_back(obs);
    rec.critic.push_back(critic);
    rec.states.emplace_back(privileged.begin(), privileged.begin() + 18);
  };
  bool over = true;
  for (int t = 0; t < steps; ++t) {
    if (over) {
      env.reset(rng);
      over = false;
    }
    record();
    const int episode_step = env.steps();
    float a[4];
    for (float& x : a) x = actions.uniform(-1.0f, 1.0f);
    const StepResult r = env.step(a, w);
    buffer.add_transition(obs.data(), privileged.data(), a, r.reward, episode_step);
    if (r.terminated || r.truncated) {
      record();
      buffer.add_final(obs.data(), privileged.data(), r.terminated ? RecordKind::terminated : RecordKind::truncated,
                       env.steps());
      over = true;
    }
  }
  return rec;
}

}  // namespace

TEST(ReplayBuffer, RebuiltObservationsEqualTheEnvironments) {
  MdpConfig c;
  c.action_history = 32;
  ReplayBuffer buffer(resolved_for_model(c, crazyflie_model()), 5000);
  const Recorded rec = fill(buffer, c, 3000, c.reward.weights.initial, 1);
  ASSERT_EQ(static_cast<size_t>(buffer.size()), rec.observations.size());
  EXPECT_EQ(buffer.transitions(), 3000);
  std::vector<float> rebuilt(c.actor_observation_dim());
  for (int64_t i = 0; i < buffer.size(); ++i) {
    buffer.actor_observation(i, rebuilt.data());
    ASSERT_EQ(rebuilt, rec.observations[i]) << "record " << i;
  }
}

TEST(ReplayBuffer, CriticSeesWhatTheEnvironmentShowsIt) {
  // Asymmetric: the stored privileged values; symmetric: the rebuilt actor observation.
  for (const bool asymmetric : {true, false}) {
    MdpConfig c;
    c.asymmetric_critic = asymmetric;
    ReplayBuffer buffer(resolved_for_model(c, crazyflie_model()), 3000);
    const Recorded rec = fill(buffer, c, 2000, c.reward.weights.initial, 4);
    std::vector<float> critic(c.critic_observation_dim());
    for (int64_t i = 0; i < buffer.size(); ++i) {
      buffer.critic_observation(i, critic.data());
      ASSERT_EQ(critic, rec.critic[i]) << "record " << i << (asymmetric ? " (asymmetric)" : " (symmetric)");
    }
  }
}

TEST(ReplayBuffer, RebuildsAcrossTheRingsEnd) {
  MdpConfig c;
  c.action_history = 5;
  ReplayBuffer buffer(resolved_for_model(c, crazyflie_model()), 301);  // wraps several times
  const Recorded rec = fill(buffer, c, 1000, c.reward.weights.initial, 2);
  std::vector<float> rebuilt(c.actor_observation_dim());
  Rng rng(0);
  const size_t total = rec.observations.size();
  for (int k = 0; k < 2000; ++k) {
    const int64_t i = buffer.sample(rng);
    ASSERT_EQ(buffer.kind(i), RecordKind::transition);
    // Record i holds the (total - age)-th recorded state, counting back from the head: the
    // newest (head - 1) is age 1, the oldest (head itself, once the ring is full) capacity.
    const int64_t age = (buffer.head() - 1 - i + buffer.capacity()) % buffer.capacity() + 1;
    buffer.actor_observation(i, rebuilt.data());
    ASSERT_EQ(rebuilt, rec.observations[total - static_cast<size_t>(age)]) << "record " << i;
  }
}

TEST(ReplayBuffer, RewardRecalculationEqualsRecomputingFromScratch) {
  const MdpConfig c = resolved_for_model(MdpConfig{}, crazyflie_model());
  ReplayBuffer buffer(c, 4000);
  const Recorded rec = fill(buffer, c, 2000, c.reward.weights.initial, 3);
  const RewardWeights w = c.reward.weights.target;
  buffer.recalculate_rewards(w);
  int checked = 0;
  for (int64_t i = 0; i < buffer.size(); ++i) {
    if (buffer.kind(i) != RecordKind::transition) continue;
    const float* s = rec.states[i].data();
    const float expected = reward_from_observation(w, c, s, buffer.action(i));
    ASSERT_NEAR(buffer.reward(i), expected, 1e-6f);
    ++checked;
  }
  EXPECT_EQ(checked, 2000);
}

TEST(ReplayBuffer, RecalculatedRewardsEqualTheEnvironmentsWithNewWeights) {
  // Replaying the same episodes with the new weights from the start gives the same rewards.
  MdpConfig c;
  c.observation_noise = false;  // the replay must not depend on the noise stream
  ReplayBuffer a(resolved_for_model(c, crazyflie_model()), 3000), b(resolved_for_model(c, crazyflie_model()), 3000);
  fill(a, c, 1500, c.reward.weights.initial, 4);
  fill(b, c, 1500, c.reward.weights.target, 4);
  a.recalculate_rewards(c.reward.weights.target);
  for (int64_t i = 0; i < a.size(); ++i) {
    if (a.kind(i) != RecordKind::transition) continue;
    ASSERT_NEAR(a.reward(i), b.reward(i), 1e-5f) << i;
  }
}

TEST(ReplayBuffer, RefusesAnUnresolvedActionBaseline) {
  // "hover" is resolved by the environment from its model; the buffer alone would use 0.
  EXPECT_THROW(ReplayBuffer(MdpConfig{}, 100), std::invalid_argument);
}

TEST(ReplayBuffer, SamplesUniformlyAmongTransitions) {
  const MdpConfig c;
  ReplayBuffer buffer(resolved_for_model(c, crazyflie_model()), 2000);
  fill(buffer, c, 1000, c.reward.weights.initial, 5);
  std::vector<int> hits(buffer.size(), 0);
  Rng rng(9);
  const int n = 200000;
  for (int k = 0; k < n; ++k) ++hits[buffer.sample(rng)];
  double expected = static_cast<double>(n) / 1000;
  int low = 0;
  for (int64_t i = 0; i < buffer.size(); ++i) {
    if (buffer.kind(i) != RecordKind::transition) {
      ASSERT_EQ(hits[i], 0);
      continue;
    }
    low += hits[i] < expected * 0.6;
  }
  EXPECT_LT(low, 5);  // binomial(200, 1/1000): below 0.6 x mean only rarely
}
