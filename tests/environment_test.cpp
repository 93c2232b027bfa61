// The paper's MDP (reference §2): reward, termination, initial distribution,
// observations, action history, curriculum, determinism, and the batch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/mdp/batch_environment.hpp"
#include "core/mdp/curriculum.hpp"
#include "core/mdp/environment.hpp"
#include "core/mdp/observation.hpp"
#include "core/mdp/reward.hpp"
#include "mdp_test_support.hpp"

using namespace rotorlab;

namespace {

MdpConfig noiseless() {
  MdpConfig c = with_state_on_time(MdpConfig{});
  c.observation_noise = false;
  c.disturbances = false;
  return c;
}

}  // namespace

TEST(Reward, EqualsHandComputedValue) {
  const MdpConfig c = MdpConfig::paper();
  const RewardWeights w{5, 5, 0.01f, 0, 0.01f};
  // p = (0.1, -0.2, 0.3), rotation of 60 deg about x: q_w = cos 30 deg.
  const float p[3] = {0.1f, -0.2f, 0.3f}, v[3] = {1, 0, -1}, omega[3] = {0.5f, 0.5f, 0.5f};
  const float a[4] = {0.334f, 1.334f - 1, -0.666f, 0.334f};
  const float qw = std::cos(0.5236f);
  // cost = 5 * 0.14 + 5 * (1 - 0.75) + 0.01 * 2 + 0 + 0.01 * (0 + 0 + 1 + 0) = 1.98
  const float expected = 2.0f - 0.5f * (5 * 0.14f + 5 * (1 - qw * qw) + 0.01f * 2 + 0.01f * 1.0f);
  EXPECT_NEAR(expected, 2.0f - 0.5f * 1.98f, 1e-4f);
  EXPECT_NEAR(reward(w, c, p, qw * qw, v, omega, a), expected, 1e-6f);
  // From an observation (rotation matrix) it is the same number.
  QuadrotorState<float> s{};
  s.set(s.position(), {p[0], p[1], p[2]});
  s.set(s.orientation(), {qw, std::sin(0.5236f), 0, 0});
  s.set(s.linear_velocity(), {v[0], v[1], v[2]});
  s.set(s.angular_velocity(), {omega[0], omega[1], omega[2]});
  float obs[kStateObservationDim];
  write_state_observation(s, obs, 1);
  EXPECT_NEAR(reward_from_observation(w, c, obs, a), expected, 1e-5f);
}

TEST(Reward, PositionNormCostsInProportionToTheDistance) {
  MdpConfig plain;
  plain.reward.action_baseline = {false, 0.334f};  // the reward alone: no model to resolve "hover" from
  plain.reward.position_norm_weight = 0;
  MdpConfig norm = plain;
  norm.reward.position_norm_weight = 2;
  const RewardWeights w{5, 5, 0.01f, 0, 0.01f};
  const float v[3] = {0, 0, 0}, omega[3] = {0, 0, 0}, a[4] = {0.334f, 0.334f, 0.334f, 0.334f};
  // |p| = 0.05 and 0.5: the squared term costs 0.0125 and 1.25, the norm 0.1 and 1 (times 0.5).
  for (const float d : {0.05f, 0.5f}) {
    const float p[3] = {0.6f * d, 0, -0.8f * d};
    const float extra = reward(w, plain, p, 1.0f, v, omega, a) - reward(w, norm, p, 1.0f, v, omega, a);
    EXPECT_NEAR(extra, 0.5f * 2 * d, 1e-6f);
  }
  // At the setpoint it costs nothing.
  const float zero[3] = {0, 0, 0};
  EXPECT_EQ(reward(w, norm, zero, 1.0f, v, omega, a), reward(w, plain, zero, 1.0f, v, omega, a));
}

TEST(Reward, EnvironmentUsesStateBeforeTheStep) {
  const MdpConfig c = noiseless();  // rotorlab's recipe: alive bonus 3, |p| weight 5
  Environment env(crazyflie_model(), c);
  env.reset(level_start(0.1f, 0, 0));
  const float a[4] = {0.334f, 0.334f, 0.334f, 0.334f};
  const StepResult r = env.step(a, c.reward.weights.initial);
  EXPECT_NEAR(r.reward, 3.0f - 0.5f * (5 * 0.01f + 5 * 0.1f), 1e-6f);
}

TEST(Reward, AnUnresolvedHoverBaselineIsNotAQuietZero) {
  const float p[3] = {0, 0, 0}, v[3] = {0, 0, 0}, omega[3] = {0, 0, 0}, a[4] = {0, 0, 0, 0};
  EXPECT_TRUE(std::isnan(reward(RewardWeights{5, 5, 1, 0, 1}, MdpConfig{}, p, 1.0f, v, omega, a)));
}

TEST(Termination, PositionBoxAndTruncation) {
  const MdpConfig c = noiseless();
  Environment env(crazyflie_model(), c);
  const float hover = static_cast<float>(crazyflie_model().action_for_rpm(hover_rpm(crazyflie_model())));
  const float a[4] = {hover, hover, hover, hover};
  env.reset(level_start(0.599f, 0, 0));
  EXPECT_FALSE(env.step(a, c.reward.weights.target).terminated);
  env.reset(level_start(0, -0.6001f, 0));
  EXPECT_TRUE(env.step(a, c.reward.weights.target).terminated);
  env.reset(level_start(0, 0, 0.61f));
  EXPECT_TRUE(env.step(a, c.reward.weights.target).terminated);
  env.reset(level_start());
  StepResult r{};
  for (int t = 0; t < 499; ++t) {
    r = env.step(a, c.reward.weights.target);
    ASSERT_FALSE(r.truncated || r.terminated) << t;
  }
  r = env.step(a, c.reward.weights.target);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
}

// The recipe's short training episodes: most sampled episodes are truncated (not
// terminated) after short_episode_steps, a fraction runs the full episode_steps, an
// explicit start always runs in full, and without them nothing more is drawn.
TEST(Termination, ShortTrainingEpisodes) {
  MdpConfig c = noiseless();
  c.short_episode_steps = 25;
  c.full_episode_fraction = 0.2f;
  c.guidance = 1;  // level starts at the origin: nothing ends before it is cut
  Environment env(crazyflie_model(), c);
  Rng rng(5);
  int full = 0;
  const int draws = 4000;
  for (int k = 0; k < draws; ++k) {
    env.reset(rng);
    ASSERT_TRUE(env.episode_limit() == 25 || env.episode_limit() == 500) << env.episode_limit();
    full += env.episode_limit() == 500;
  }
  EXPECT_NEAR(static_cast<double>(full) / draws, 0.2, 0.03);  // 4.7 binomial sd
  const float hover = static_cast<float>(crazyflie_model().action_for_rpm(hover_rpm(crazyflie_model())));
  const float a[4] = {hover, hover, hover, hover};
  do env.reset(rng);
  while (env.episode_limit() != 25);
  for (int t = 0; t < 24; ++t) {
    const StepResult r = env.step(a, c.reward.weights.target);
    ASSERT_FALSE(r.truncated) << t;
  }
  const StepResult cut = env.step(a, c.reward.weights.target);
  EXPECT_TRUE(cut.truncated);
  EXPECT_FALSE(cut.terminated) << "a cut episode is truncated: the critic bootstraps what follows";
  env.reset(level_start());
  EXPECT_EQ(env.episode_limit(), 500);
  // The batch draws the same way per restarted episode.
  BatchEnvironment batch(crazyflie_model(), c, 256, 1);
  int cut_at_25 = 0;
  for (int t = 0; t < 25; ++t) {
    std::vector<float> actions(4 * batch.width(), hover);
    batch.step(actions.data(), c.reward.weights.target);
    if (t == 24)
      for (int i = 0; i < 256; ++i) cut_at_25 += batch.truncated()[i] != 0;
  }
  EXPECT_GT(cut_at_25, 150);
  EXPECT_LT(cut_at_25, 256);
  // Off (the paper): every episode runs in full and the random stream is the paper's.
  c.short_episode_steps = 0;
  Rng a_rng(7), b_rng(7);
  EXPECT_EQ(sample_episode_steps(c, a_rng), 500);
  EXPECT_EQ(a_rng.uniform(), b_rng.uniform());
}

TEST(Termination, VelocityLimitEndsAFreeFallWhenItIsReached) {
  // Rotors off without delay: free fall from rest, v_z = -g t, exact under RK4. With a
  // 2 m/s limit the episode ends on the first step past t = 2 / g = 0.204 s, i.e. the
  // 21st, long before the 0.6 m box (the drone has fallen 0.22 m by then).
  MdpConfig c = noiseless();
  c.rotor_delay = false;
  c.linear_velocity_limit = 2.0f;
  Environment env(crazyflie_model(), c);
  env.reset(level_start());
  const float off[4] = {-1, -1, -1, -1};
  int steps = 0;
  for (bool terminated = false; !terminated && steps < 100; ++steps)
    terminated = env.step(off, c.reward.weights.target).terminated;
  EXPECT_EQ(steps, 21);
  EXPECT_NEAR(env.state().linear_velocity()[2], -9.81f * 0.21f, 1e-4);
  EXPECT_NEAR(env.state().position()[2], -0.5f * 9.81f * 0.21f * 0.21f, 1e-4);
}

TEST(Termination, NonFiniteStateIsTerminal) {
  QuadrotorState<float> s{};
  s.set(s.orientation(), {1, 0, 0, 0});
  const MdpConfig c;
  EXPECT_FALSE(is_terminal(s, c));
  s.linear_velocity()[1] = std::nanf("");
  EXPECT_TRUE(is_terminal(s, c));
}

TEST(InitialState, DistributionMatchesReference) {
  const MdpConfig c = MdpConfig::paper();
  const QuadrotorModel m = crazyflie_model();
  Rng rng(5);
  const int n = 20000;
  int guided = 0;
  double max_angle = 0, force_var = 0, torque_var = 0;
  float max_p = 0, max_v = 0, max_w = 0;
  for (int i = 0; i < n; ++i) {
    const EpisodeStart e = sample_episode_start(m, c, rng);
    const auto& s = e.state;
    const float* q = s.orientation();
    ASSERT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0f, 1e-5f);
    const bool at_origin = s.position()[0] == 0 && s.position()[1] == 0 && s.position()[2] == 0 && q[0] == 1;
    guided += at_origin;
    max_angle = std::max(max_angle, 2 * std::acos(std::min(1.0, std::abs(double(q[0])))));
    for (int k = 0; k < 3; ++k) {
      max_p = std::max(max_p, std::abs(s.position()[k]));
      max_v = std::max(max_v, std::abs(s.linear_velocity()[k]));
      max_w = std::max(max_w, std::abs(s.angular_velocity()[k]));
      force_var += e.disturbance.force[k] * e.disturbance.force[k];
      torque_var += e.disturbance.torque[k] * e.disturbance.torque[k];
    }
    for (int k = 0; k < 4; ++k) ASSERT_FLOAT_EQ(s.rpm()[k], 10851.0f);
  }
  EXPECT_NEAR(static_cast<double>(guided) / n, 0.1, 0.008);
  EXPECT_LE(max_angle, M_PI / 2 + 1e-5);
  EXPECT_GT(max_angle, M_PI / 2 * 0.97);  // the bound is reached, not undershot
  EXPECT_LE(max_p, 0.2f);
  EXPECT_GT(max_p, 0.199f);
  EXPECT_LE(max_v, 1.0f);
  EXPECT_GT(max_v, 0.999f);
  EXPECT_LE(max_w, 1.0f);
  const double weight = 0.027 * 9.81;
  EXPECT_NEAR(std::sqrt(force_var / (3 * n)), weight / 20, weight / 20 * 0.03);
  EXPECT_NEAR(std::sqrt(torque_var / (3 * n)), weight / 10000, weight / 10000 * 0.03);
}

TEST(InitialState, DisturbancesOffAndUniformOption) {
  MdpConfig c;
  c.disturbances = false;
  Rng rng(1);
  const auto off = sample_episode_start(crazyflie_model(), c, rng);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(off.disturbance.force[k], 0.0f);
  c.disturbances = true;
  c.disturbance_distribution = DisturbanceDistribution::uniform;
  const float bound = 0.027f * 9.81f * c.disturbance_force;
  for (int i = 0; i < 1000; ++i) {
    const auto e = sample_episode_start(crazyflie_model(), c, rng);
    for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(e.disturbance.force[k]), bound * 1.0001f);
  }
}

TEST(Observation, LayoutOfActorAndCritic) {
  MdpConfig c = noiseless();
  c.position_integral_gain = 0;  // the paper's layout (integral action: position_integral_test)
  EXPECT_EQ(c.actor_observation_dim(), 146);
  EXPECT_EQ(c.critic_observation_dim(), 28);  // the paper's privileged observation
  Environment env(crazyflie_model(), c);
  EpisodeStart e = level_start(0.1f, 0.2f, 0.3f);
  // 90 degrees about z: R = [[0,-1,0],[1,0,0],[0,0,1]].
  e.state.set(e.state.orientation(), {std::sqrt(0.5f), 0, 0, std::sqrt(0.5f)});
  e.state.set(e.state.linear_velocity(), {1, 2, 3});
  e.state.set(e.state.angular_velocity(), {4, 5, 6});
  e.state.set(e.state.rpm(), {0, 21702, 10851, 5425.5f});
  e.disturbance.force = {0.01f, 0.02f, 0.03f};
  e.disturbance.torque = {1e-5f, 2e-5f, 3e-5f};
  env.reset(e);
  std::vector<float> actor(c.actor_observation_dim()), critic(c.critic_observation_dim());
  Rng rng(0);
  env.observe(actor.data(), critic.data(), rng);
  const float expected[18] = {0.1f, 0.2f, 0.3f, 0, -1, 0, 1, 0, 0, 0, 0, 1, 1, 2, 3, 4, 5, 6};
  for (int i = 0; i < 18; ++i) {
    EXPECT_NEAR(actor[i], expected[i], 1e-6f) << i;
    EXPECT_NEAR(critic[i], expected[i], 1e-6f) << i;
  }
  for (int i = 18; i < 146; ++i) EXPECT_EQ(actor[i], 0.0f);  // history: normalised initial rpm
  const float tail[10] = {0.01f, 0.02f, 0.03f, 1e-5f, 2e-5f, 3e-5f, -1, 1, 0, -0.5f};
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(critic[18 + i], tail[i], 1e-6f) << i;
}

TEST(Observation, DimensionsFollowConfiguration) {
  MdpConfig c;
  c.action_history = 0;
  EXPECT_EQ(c.actor_observation_dim(), 18);
  EXPECT_EQ(c.critic_observation_dim(), 31);  // with the recipe's integral action
  c.position_integral_gain = 0;
  EXPECT_EQ(c.critic_observation_dim(), 28);
  c.rotor_delay = false;
  EXPECT_EQ(c.critic_observation_dim(), 24);
  c.asymmetric_critic = false;
  EXPECT_EQ(c.critic_observation_dim(), 18);
  c.action_history = 8;
  EXPECT_EQ(c.actor_observation_dim(), 50);
  EXPECT_EQ(c.critic_observation_dim(), 50);
}

TEST(Observation, NoiseHasReferenceStandardDeviation) {
  const MdpConfig c;
  Environment env(crazyflie_model(), c);
  env.reset(level_start());
  const int n = 40000;
  std::vector<double> sum2(18, 0.0);
  std::vector<float> actor(c.actor_observation_dim()), critic(c.critic_observation_dim()), clean(18);
  write_state_observation(env.state(), clean.data(), 1);
  Rng rng(11);
  for (int t = 0; t < n; ++t) {
    env.observe(actor.data(), critic.data(), rng);
    for (int i = 0; i < 18; ++i) {
      sum2[i] += (actor[i] - clean[i]) * (actor[i] - clean[i]);
      ASSERT_EQ(critic[i], clean[i]);  // the critic's view is noise-free
    }
    for (int i = 18; i < 146; ++i) ASSERT_EQ(actor[i], 0.0f);  // no noise on the history
  }
  for (int i = 0; i < 18; ++i) {
    const double expected = i < 3 ? 0.001 : i < 12 ? 0.001 : 0.002;
    EXPECT_NEAR(std::sqrt(sum2[i] / n), expected, expected * 0.03) << i;
  }
}

TEST(Observation, SymmetricCriticSeesActorObservation) {
  MdpConfig c;
  c.asymmetric_critic = false;
  Environment env(crazyflie_model(), c);
  Rng rng(2);
  env.reset(rng);
  std::vector<float> actor(c.actor_observation_dim()), critic(c.critic_observation_dim());
  env.observe(actor.data(), critic.data(), rng);
  EXPECT_EQ(actor, critic);
}

TEST(ActionHistory, OldestFirstNewestLastClamped) {
  MdpConfig c = noiseless();
  c.action_history = 3;
  Environment env(crazyflie_model(), c);
  env.reset(level_start());
  std::vector<float> obs(c.actor_observation_dim());
  Rng rng(0);
  for (int t = 1; t <= 5; ++t) {
    const float v = 0.1f * t;
    const float a[4] = {v, -v, v + 0.01f, t == 5 ? 3.0f : v};
    env.step(a, c.reward.weights.target);
  }
  env.observe(obs.data(), nullptr, rng);
  // History holds the actions of steps 3, 4, 5.
  EXPECT_NEAR(obs[18 + 0], 0.3f, 1e-6f);
  EXPECT_NEAR(obs[18 + 1], -0.3f, 1e-6f);
  EXPECT_NEAR(obs[18 + 4], 0.4f, 1e-6f);
  EXPECT_NEAR(obs[18 + 8], 0.5f, 1e-6f);
  EXPECT_NEAR(obs[18 + 10], 0.51f, 1e-6f);
  EXPECT_EQ(obs[18 + 11], 1.0f);  // clamped
}

TEST(Curriculum, MultipliesEveryIntervalAndCaps) {
  const MdpConfig c = MdpConfig::paper();  // the reference's factors
  Curriculum cur(c);
  EXPECT_EQ(cur.weights(), c.reward.weights.initial);
  EXPECT_FALSE(cur.due(0));
  EXPECT_FALSE(cur.due(99999));
  EXPECT_TRUE(cur.due(100000));
  cur.advance();
  EXPECT_FLOAT_EQ(cur.weights().position, 6.0f);
  EXPECT_FLOAT_EQ(cur.weights().linear_velocity, 0.014f);
  EXPECT_FLOAT_EQ(cur.weights().action, 0.014f);
  for (int i = 0; i < 40; ++i) cur.advance();
  EXPECT_EQ(cur.weights(), c.reward.weights.target);
  MdpConfig off;
  off.curriculum = false;
  Curriculum none(off);
  EXPECT_EQ(none.weights(), off.reward.weights.target);
  EXPECT_FALSE(none.due(100000));
}

TEST(Determinism, SameSeedSameEpisodes) {
  const MdpConfig c;
  const auto run = [&](uint64_t seed) {
    Environment env(crazyflie_model(), c);
    Rng rng(seed);
    env.reset(rng);
    std::vector<float> obs(146), trace;
    for (int t = 0; t < 300; ++t) {
      env.observe(obs.data(), nullptr, rng);
      const float a[4] = {obs[0], obs[5], 0.3f, obs[13]};
      const StepResult r = env.step(a, c.reward.weights.target);
      trace.push_back(r.reward);
      trace.insert(trace.end(), obs.begin(), obs.begin() + 18);
      if (r.terminated || r.truncated) env.reset(rng);
    }
    return trace;
  };
  EXPECT_EQ(run(9), run(9));
  EXPECT_NE(run(9), run(10));
}

// A late observation: with the state part d steps late (position and velocity d_pv), the
// actor sees at step t what an environment without the delay, flown with the same actions
// from the same start, showed at step t - d (the start before that); the action history is
// never late.
TEST(LateObservation, IsTheObservationOfThatManyStepsBefore) {
  MdpConfig plain = noiseless();
  MdpConfig late = plain;
  late.observation_delay = 2;
  late.position_velocity_delay = 5;
  const QuadrotorModel m = crazyflie_model();
  Environment a(m, plain), b(m, late);
  Rng rng(4);
  const EpisodeStart start = sample_episode_start(m, plain, rng);
  a.reset(start);
  b.reset(start);
  std::vector<std::vector<float>> seen;
  std::vector<float> obs(146), obs_late(146);
  for (int t = 0; t < 40; ++t) {
    a.observe(obs.data(), nullptr, rng);
    b.observe(obs_late.data(), nullptr, rng);
    seen.push_back(obs);
    for (int k = 0; k < 146; ++k) {
      const int d = k < kStateObservationDim ? observation_delay_of(late.fixed_observation_delay(), k) : 0;
      EXPECT_EQ(d, k < 3 || (k >= 12 && k < 15) ? 5 : (k < kStateObservationDim ? 2 : 0));
      ASSERT_EQ(obs_late[k], seen[static_cast<size_t>(std::max(t - d, 0))][k]) << "step " << t << " value " << k;
    }
    const float action[4] = {0.1f * std::sin(0.2f * t), 0.05f, -0.05f, 0.02f * t - 0.3f};
    a.step(action, plain.reward.weights.target);
    b.step(action, plain.reward.weights.target);
  }
}

// Random delays: every episode draws each delay uniformly from 0 to the configured one,
// and the environment flies the drawn one (the same observations as a fixed delay of
// those steps); without them nothing is drawn, so other runs keep their random streams.
TEST(RandomObservationDelay, DrawsEveryDelayUpToTheConfiguredOnesAndFliesTheDrawnOne) {
  MdpConfig c = noiseless();
  c.observation_delay = 2;
  c.position_velocity_delay = 5;
  const QuadrotorModel m = crazyflie_model();
  Rng a(7), b(7);
  const EpisodeStart plain = sample_episode_start(m, c, a);
  EXPECT_FALSE(plain.delay.has_value());
  c.random_observation_delay = true;
  const EpisodeStart drawn = sample_episode_start(m, c, b);
  ASSERT_TRUE(drawn.delay.has_value());
  for (int k = 0; k < QuadrotorState<float>::kSize; ++k) EXPECT_EQ(drawn.state[k], plain.state[k]);  // drawn last
  for (int k = 0; k < 3; ++k) EXPECT_EQ(drawn.disturbance.force[k], plain.disturbance.force[k]);
  std::vector<int> state_counts(3, 0), pv_counts(6, 0);
  for (int i = 0; i < 3000; ++i) {
    const ObservationDelay d = *sample_episode_start(m, c, b).delay;
    ASSERT_TRUE(d.state >= 0 && d.state <= 2 && d.position_velocity >= 0 && d.position_velocity <= 5);
    ++state_counts[d.state];
    ++pv_counts[d.position_velocity];
  }
  for (int n : state_counts) EXPECT_NEAR(n, 1000, 150);
  for (int n : pv_counts) EXPECT_NEAR(n, 500, 120);

  MdpConfig fixed = noiseless();
  fixed.observation_delay = 1;
  fixed.position_velocity_delay = 3;
  Environment random_env(m, c), fixed_env(m, fixed);
  EpisodeStart start = drawn;
  start.delay = ObservationDelay{1, 3};
  random_env.reset(start);
  start.delay.reset();
  fixed_env.reset(start);
  std::vector<float> x(146), y(146);
  for (int t = 0; t < 30; ++t) {
    random_env.observe(x.data(), nullptr, a);
    fixed_env.observe(y.data(), nullptr, a);
    ASSERT_EQ(x, y) << "step " << t;
    const float action[4] = {0.1f * std::sin(0.3f * t), -0.05f, 0.05f, 0.01f * t};
    random_env.step(action, c.reward.weights.target);
    fixed_env.step(action, c.reward.weights.target);
  }
}

// The steady push is a fraction of the weight on top of the drawn disturbance.
TEST(SteadyPush, AddsThatFractionOfTheWeightToEveryEpisodesForce) {
  MdpConfig c = noiseless();
  c.steady_push = {0.2f, -0.1f, 0.0f};
  const QuadrotorModel m = crazyflie_model();
  Rng rng(5);
  const EpisodeStart e = sample_episode_start(m, c, rng);
  const float weight = static_cast<float>(m.mass * m.gravity.norm());
  EXPECT_FLOAT_EQ(e.disturbance.force[0], 0.2f * weight);
  EXPECT_FLOAT_EQ(e.disturbance.force[1], -0.1f * weight);
  EXPECT_EQ(e.disturbance.force[2], 0.0f);
  c.disturbances = true;  // drawn and pushed: the draw moves by exactly the push
  Rng r1(6), r2(6);
  MdpConfig unpushed = c;
  unpushed.steady_push = {};
  EXPECT_FLOAT_EQ(sample_episode_start(m, c, r1).disturbance.force[0],
                  sample_episode_start(m, unpushed, r2).disturbance.force[0] + 0.2f * weight);
}

// A sagging battery: a held command's thrust (rotor speed squared) falls linearly over the
// episode, by thrust_sag at its end.
TEST(ThrustSag, AHeldCommandsThrustFallsLinearlyOverTheEpisode) {
  MdpConfig c = noiseless();
  c.rotor_delay = false;  // the rotor speed is the setpoint at once
  c.thrust_sag = 0.15f;
  c.episode_steps = 100;
  c.short_episode_steps = 0;
  const QuadrotorModel m = crazyflie_model();
  Environment env(m, c);
  Rng rng(8);
  env.reset(sample_episode_start(m, c, rng));
  const float action[4] = {0.2f, 0.2f, 0.2f, 0.2f};
  const double nominal = m.rpm_min + (0.2 + 1) / 2 * (m.rpm_max - m.rpm_min);
  for (int t = 0; t < 100; ++t) {
    env.step(action, c.reward.weights.target);
    const double rpm = env.state().rpm()[0];
    EXPECT_NEAR(rpm * rpm / (nominal * nominal), 1 - 0.15 * t / 100, 1e-5) << t;
  }
}

// Same start, same actions: the vectorised batch and the single environment agree, with
// and without integral action (its shift is part of the observation compared), with late
// observations (fixed, and drawn per episode) and with a sagging battery.
struct BatchCase {
  float integral_gain;
  int observation_delay, position_velocity_delay;
  float thrust_sag;
  bool random_delay = false;
};
class BatchMatchesSingle : public ::testing::TestWithParam<BatchCase> {};

TEST_P(BatchMatchesSingle, StatesRewardsAndObservations) {
  MdpConfig c = noiseless();
  c.position_integral_gain = GetParam().integral_gain;
  c.observation_delay = GetParam().observation_delay;
  c.position_velocity_delay = GetParam().position_velocity_delay;
  c.thrust_sag = GetParam().thrust_sag;
  c.random_observation_delay = GetParam().random_delay;
  const QuadrotorModel m = crazyflie_model();
  const int n = 37;  // not a multiple of the pack width
  BatchEnvironment batch(m, c, n, 1);
  std::vector<Environment> singles(n, Environment(m, c));
  Rng rng(3);
  for (int i = 0; i < n; ++i) {
    const EpisodeStart e = sample_episode_start(m, c, rng);
    batch.reset(i, e);
    singles[i].reset(e);
  }
  std::vector<float> actions(4 * batch.width()), obs(146);
  std::vector<bool> ended(n, false);  // the batch restarts an ended episode; stop comparing it
  for (int t = 0; t < 20; ++t) {
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 4; ++k) actions[k * batch.width() + i] = std::sin(0.3f * t + i + k) * 0.5f + 0.3f;
    batch.step(actions.data(), c.reward.weights.target);
    for (int i = 0; i < n; ++i) {
      if (ended[i]) continue;
      const float a[4] = {actions[i], actions[batch.width() + i], actions[2 * batch.width() + i],
                          actions[3 * batch.width() + i]};
      const StepResult r = singles[i].step(a, c.reward.weights.target);
      ASSERT_NEAR(batch.reward()[i], r.reward, 1e-4f);
      ASSERT_EQ(batch.terminated()[i] != 0, r.terminated) << "env " << i << " step " << t;
      if (r.terminated || r.truncated) {
        ended[i] = true;
        continue;
      }
      const auto s = batch.state(i);
      for (int k = 0; k < QuadrotorState<float>::kSize; ++k)
        ASSERT_NEAR(s[k], singles[i].state()[k], 1e-4f * (k >= 13 ? 1e4f : 1.0f)) << "env " << i << " value " << k;
      singles[i].observe(obs.data(), nullptr, rng);
      for (int k = 0; k < 146; ++k) ASSERT_NEAR(batch.observation()[k * batch.width() + i], obs[k], 1e-4f) << k;
    }
  }
}
INSTANTIATE_TEST_SUITE_P(Batch, BatchMatchesSingle,
                         ::testing::Values(BatchCase{0.0f, 0, 0, 0.0f}, BatchCase{2.0f, 0, 0, 0.0f},
                                           BatchCase{2.0f, 2, 0, 0.0f}, BatchCase{0.0f, 1, 5, 0.0f},
                                           BatchCase{2.0f, 0, 0, 0.3f}, BatchCase{2.0f, 2, 5, 0.0f, true}),
                         [](const ::testing::TestParamInfo<BatchCase>& info) {
                           const BatchCase& b = info.param;
                           return "integral" + std::to_string(static_cast<int>(b.integral_gain)) + "_delay" +
                                  std::to_string(b.observation_delay) + "_" + std::to_string(b.position_velocity_delay) +
                                  (b.random_delay ? "_random" : "") + "_sag" + std::to_string(static_cast<int>(10 * b.thrust_sag));
                         });

TEST(Batch, SameSeedSameNumbers) {
  const MdpConfig c;
  const auto run = [&](uint64_t seed) {
    BatchEnvironment batch(crazyflie_model(), c, 64, seed);
    std::vector<float> actions(4 * batch.width(), 0.2f);
    double sum = 0;
    for (int t = 0; t < 200; ++t) {
      batch.step(actions.data(), c.reward.weights.target);
      for (int i = 0; i < 64; ++i) sum += batch.reward()[i] + batch.observation()[i];
    }
    return sum;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4), run(5));
}

// The evaluations spread a batch's lanes over two threads: start_step, step_lanes on
// ranges in any order, finish_step give step()'s numbers, with noise, a late state, the
// integral's shift and restarts (the random delays draw per episode).
TEST(Batch, StepInLaneRangesEqualsStep) {
  MdpConfig c;
  c.position_integral_gain = 2.0f;
  c.observation_delay = 2;
  c.position_velocity_delay = 5;
  c.random_observation_delay = true;
  const int n = 40, dim = c.actor_observation_dim();
  BatchEnvironment whole(crazyflie_model(), c, n, 8), parts(crazyflie_model(), c, n, 8);
  const int w = whole.width(), split = BatchEnvironment::kLaneBlock;
  std::vector<float> actions(4 * static_cast<size_t>(w));
  int restarts = 0;
  for (int t = 0; t < 300; ++t) {
    for (int i = 0; i < 4 * w; ++i) actions[i] = std::sin(0.05f * t + 0.7f * i) * 0.6f;
    whole.step(actions.data(), c.reward.weights.target);
    parts.start_step();
    parts.step_lanes(actions.data(), c.reward.weights.target, split, w);
    parts.step_lanes(actions.data(), c.reward.weights.target, 0, split);
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(parts.reward()[i], whole.reward()[i]) << "step " << t << " lane " << i;
      ASSERT_EQ(parts.terminated()[i], whole.terminated()[i]);
      ASSERT_EQ(parts.truncated()[i], whole.truncated()[i]);
      restarts += whole.terminated()[i] || whole.truncated()[i];
    }
    parts.finish_step();
    for (int k = 0; k < dim; ++k)
      for (int i = 0; i < n; ++i)
        ASSERT_EQ(parts.observation()[k * w + i], whole.observation()[k * w + i]) << "step " << t << " feature " << k;
  }
  EXPECT_GT(restarts, 0);
}

TEST(Batch, NonFiniteStateTerminates) {
  MdpConfig c = noiseless();
  BatchEnvironment batch(crazyflie_model(), c, 16, 1);
  EpisodeStart e = level_start();
  e.state.linear_velocity()[2] = std::numeric_limits<float>::infinity();
  batch.reset(3, e);
  e = level_start();
  e.state.angular_velocity()[0] = std::nanf("");
  batch.reset(5, e);
  std::vector<float> actions(4 * batch.width(), 0.334f);
  batch.step(actions.data(), c.reward.weights.target);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(batch.terminated()[i], i == 3 || i == 5) << i;
}
