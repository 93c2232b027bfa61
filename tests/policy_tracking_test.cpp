// The policy tracker shows the network the drone relative to the reference, clipped per
// axis, and leaves every other input alone. A linear "policy" whose outputs read chosen
// inputs makes what the network is fed visible.
#include <gtest/gtest.h>

#include "core/control/policy_controller.hpp"
#include "core/control/tracking.hpp"
#include "core/mdp/position_integral.hpp"

using namespace rotorlab;

namespace {

// Outputs: input 0 (x offset), input 12 (x velocity offset), input 2 (z offset), input 18
// (the oldest action in the history).
nn::Mlp<float> probe(int inputs) {
  nn::Mlp<float> net({inputs, 4}, nn::Activation::identity, nn::Activation::identity);
  auto& w = net.layer(0).weight;
  w.setZero();
  net.layer(0).bias.setZero();
  w(0, 0) = 1;
  w(1, 12) = 1;
  w(2, 2) = 1;
  w(3, 18) = 1;
  return net;
}

}  // namespace

TEST(PolicyTracking, TrainingClipIsTheTrainingBox) {
  MdpConfig mdp;
  const TrackingClip clip = training_clip(mdp);
  EXPECT_EQ(clip.position_m, mdp.position_limit);
  EXPECT_EQ(clip.velocity_m_s, 2.0);
}

TEST(PolicyTracking, FeedsClippedOffsets) {
  const MdpConfig mdp;
  const int dim = mdp.actor_observation_dim();
  const nn::Mlp<float> net = probe(dim);
  PolicyController policy(net, dim, {0.6, 2.0});
  std::vector<float> observation(dim, 0.0f);
  observation[18] = 0.25f;
  TrajectoryPoint reference;
  reference.position = {1.0, 0.5, 0.3};
  reference.velocity = {2.5, 0, 0};

  // Inside the clip: exact offsets (position minus reference, velocity minus reference).
  observation[0] = 1.2f, observation[2] = 0.1f, observation[12] = 1.0f;
  float action[4];
  policy.act(observation.data(), reference, action);
  EXPECT_NEAR(action[0], 0.2f, 1e-6f);
  EXPECT_NEAR(action[1], -1.5f, 1e-6f);
  EXPECT_NEAR(action[2], -0.2f, 1e-6f);
  EXPECT_EQ(action[3], 0.25f);  // history passed through

  // Beyond: clipped to the box per axis, both signs.
  observation[0] = -0.5f, observation[2] = 1.5f, observation[12] = -1.0f;
  policy.act(observation.data(), reference, action);
  EXPECT_FLOAT_EQ(action[0], -0.6f);
  EXPECT_FLOAT_EQ(action[1], -2.0f);
  EXPECT_FLOAT_EQ(action[2], 0.6f);
  // The caller's observation is not modified.
  EXPECT_EQ(observation[0], -0.5f);
}

TEST(PolicyTracking, IntegratesTheOffsetToTheReferenceWhenTrainedWithIntegralAction) {
  MdpConfig mdp;
  mdp.position_integral_gain = 1.0f;
  mdp.position_integral_limit = 0.03f;
  const int dim = mdp.actor_observation_dim();
  const nn::Mlp<float> net = probe(dim);
  PolicyController policy(net, dim, {0.6, 2.0}, position_integral(mdp, 0.01));
  std::vector<float> observation(dim, 0.0f);
  TrajectoryPoint reference;
  reference.position = {1.0, 0.5, 0.3};
  observation[0] = 1.2f;  // 0.2 m past the reference in x
  observation[2] = 0.3f;  // on it in z
  float action[4];
  for (int k = 1; k <= 10; ++k) {
    policy.act(observation.data(), reference, action);
    EXPECT_NEAR(action[0], 0.2f + 0.01f * 0.2f * static_cast<float>(k), 1e-6f) << k;  // p + s
    EXPECT_NEAR(action[2], 0.0f, 1e-6f);
  }
  for (int k = 0; k < 100; ++k) policy.act(observation.data(), reference, action);
  EXPECT_NEAR(action[0], 0.23f, 1e-6f);  // the shift stops at its limit
  policy.reset();  // a new flight starts without a shift
  policy.act(observation.data(), reference, action);
  EXPECT_NEAR(action[0], 0.202f, 1e-6f);
}

TEST(PolicyTracking, RefusesAMismatchedNetwork) {
  const nn::Mlp<float> net = probe(146);
  EXPECT_THROW(PolicyController(net, 18, {0.6, 2.0}), std::invalid_argument);
  EXPECT_THROW(PolicyController(net, 146, {0.0, 2.0}), std::invalid_argument);
}

TEST(PolicyTracking, FlightsStartAtTheFirstPointAndCrashesAreInfinite) {
  // A policy that always commands zero (below hover): it falls from the first point.
  const MdpConfig mdp;
  nn::Mlp<float> net({mdp.actor_observation_dim(), 4}, nn::Activation::identity, nn::Activation::identity);
  net.layer(0).weight.setZero();
  net.layer(0).bias.setZero();
  PolicyController policy(net, mdp.actor_observation_dim(), training_clip(mdp));
  TrackingConditions conditions;
  conditions.settle_s = 0.5;
  const TrackingResult r = track(crazyflie_model(), mdp, LissajousTrajectory(5.5, 1), policy, conditions);
  EXPECT_LT((r.samples.front().position - Eigen::Vector3f(1, 0, 0)).norm(), 0.01f);
  EXPECT_NEAR(r.samples.front().time_s, -0.5, 1e-9);  // the start, before the first step
  ASSERT_TRUE(r.crashed);
  EXPECT_FALSE(std::isfinite(r.rmse_m));
  EXPECT_GT(r.samples.back().reference.z() - r.samples.back().position.z(), 1.0f);  // it fell
}
