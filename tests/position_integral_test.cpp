// Integral action around the policy (core/mdp/position_integral.hpp): the policy sees
// p + s with s the bounded integral k_i * integral of p, the critic sees s among its
// privileged values, and every place the policy flies computes the same s.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core/mdp/environment.hpp"
#include "core/mdp/position_integral.hpp"
#include "mdp_test_support.hpp"

using namespace rotorlab;

namespace {

MdpConfig with_integral(float gain, float limit) {
  MdpConfig c = with_state_on_time(MdpConfig{});
  c.observation_noise = false;
  c.disturbances = false;
  c.position_integral_gain = gain;
  c.position_integral_limit = limit;
  return c;
}

}  // namespace

TEST(PositionIntegral, AdvancesByGainTimesStepTimesErrorAndStopsAtTheLimit) {
  const PositionIntegral integral = position_integral(with_integral(2.0f, 0.05f), 0.01);
  EXPECT_FLOAT_EQ(integral.gain_dt, 0.02f);
  float shift[3] = {0, 0, 0};
  const float error[3] = {0.1f, -0.3f, 0.0f};
  advance_position_integral(integral, error, shift);
  EXPECT_FLOAT_EQ(shift[0], 0.002f);
  EXPECT_FLOAT_EQ(shift[1], -0.006f);
  EXPECT_EQ(shift[2], 0.0f);
  for (int k = 0; k < 100; ++k) advance_position_integral(integral, error, shift);
  EXPECT_FLOAT_EQ(shift[0], 0.05f);   // anti-windup, both signs
  EXPECT_FLOAT_EQ(shift[1], -0.05f);
  const float back[3] = {-0.1f, 0.3f, 0.0f};
  advance_position_integral(integral, back, shift);  // it leaves the limit at once when the error turns
  EXPECT_FLOAT_EQ(shift[0], 0.048f);
  EXPECT_FLOAT_EQ(shift[1], -0.044f);
}

TEST(PositionIntegral, TheActorSeesPositionPlusShiftAndTheCriticTheShift) {
  const MdpConfig c = with_integral(2.0f, 0.05f);
  EXPECT_EQ(c.actor_observation_dim(), 146);  // the same layout as without: p is shifted
  EXPECT_EQ(c.critic_observation_dim(), 31);  // the paper's 28 and s
  Environment env(crazyflie_model(), c);
  env.reset(level_start(0.1f, -0.02f, 0.0f));
  std::vector<float> actor(146), critic(31);
  Rng rng(0);
  // The start's error is integrated before the first observation, as every control step's.
  float shift[3] = {0.02f * 0.1f, -0.02f * 0.02f, 0};
  const float hover = static_cast<float>(crazyflie_model().action_for_rpm(hover_rpm(crazyflie_model())));
  const float a[4] = {hover, hover, hover, hover};
  for (int t = 0; t < 200; ++t) {
    env.observe(actor.data(), critic.data(), rng);
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(actor[i], env.state().position()[i] + shift[i], 1e-6f) << "step " << t;
      ASSERT_NEAR(critic[i], env.state().position()[i], 1e-7f);  // the critic's p is the true one
      ASSERT_NEAR(critic[28 + i], shift[i], 1e-7f);
    }
    env.step(a, c.reward.weights.target);
    // What the environment integrates: the position after the step, one control period.
    float p[3];
    std::copy(env.state().position(), env.state().position() + 3, p);
    for (int i = 0; i < 3; ++i) shift[i] = std::clamp(shift[i] + 0.02f * p[i], -0.05f, 0.05f);
  }
  EXPECT_FLOAT_EQ(shift[0], 0.05f);  // 10 cm for 2 s at k_i = 2: the shift reached its limit
  // A new episode starts without a shift.
  env.reset(level_start(0.1f, 0, 0));
  env.observe(actor.data(), critic.data(), rng);
  EXPECT_FLOAT_EQ(actor[0], 0.1f + 0.02f * 0.1f);
  EXPECT_FLOAT_EQ(critic[28], 0.02f * 0.1f);
}

TEST(PositionIntegral, OffIsThePapersObservation) {
  MdpConfig c = with_integral(0.0f, 0.3f);
  EXPECT_FALSE(c.position_integral());
  EXPECT_EQ(c.critic_observation_dim(), 28);
  Environment env(crazyflie_model(), c);
  env.reset(level_start(0.1f, 0, 0));
  std::vector<float> actor(146);
  Rng rng(0);
  const float a[4] = {0.334f, 0.334f, 0.334f, 0.334f};
  for (int t = 0; t < 50; ++t) env.step(a, c.reward.weights.target);
  env.observe(actor.data(), nullptr, rng);
  EXPECT_EQ(actor[0], env.state().position()[0]);
  EXPECT_EQ(MdpConfig::paper().position_integral_gain, 0.0f);
}
