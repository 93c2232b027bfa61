// Evaluation in pieces (what the browser's worker runs) gives evaluate_policy's numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rl/evaluation.hpp"
#include "core/util/random.hpp"

using namespace rotorlab;

TEST(PolicyEvaluation, InPiecesEqualsWhole) {
  const MdpConfig mdp;
  // An untrained actor: its episodes end at different steps, so the pieces cut across
  // episode ends.
  Rng rng(3);
  nn::Mlp<float> actor({mdp.actor_observation_dim(), 16, 4}, nn::Activation::fast_tanh, nn::Activation::fast_tanh);
  auto uniform = [&rng] { return rng.uniform(); };
  actor.init(uniform);
  const EvaluationResult whole = evaluate_policy(actor, crazyflie_model(), mdp, 24, 11);

  PolicyEvaluation pieces(actor, crazyflie_model(), mdp, 24, 11);
  actor.layer(0).bias.setConstant(5.0f);  // the evaluation flies its own copy
  int calls = 0;
  while (!pieces.advance(7)) ++calls;
  EXPECT_GT(calls, 2);
  EXPECT_TRUE(pieces.done());
  const EvaluationResult r = pieces.result();
  EXPECT_EQ(r.episodes, 24);
  EXPECT_EQ(r.length_mean, whole.length_mean);
  EXPECT_EQ(r.length_std, whole.length_std);
  EXPECT_EQ(r.return_mean, whole.return_mean);
  EXPECT_EQ(r.return_std, whole.return_std);
  EXPECT_GT(whole.length_mean, 1.0);
  EXPECT_LT(whole.length_mean, mdp.episode_steps);
}

namespace {

// An actor that ignores its input and commands `rpm` on every rotor.
nn::Mlp<float> constant_actor(const MdpConfig& mdp, const QuadrotorModel& model, double rpm) {
  nn::Mlp<float> actor({mdp.actor_observation_dim(), 4, 4}, nn::Activation::tanh, nn::Activation::tanh);
  actor.layer(0).weight.setZero();
  actor.layer(0).bias.setZero();
  actor.layer(1).weight.setZero();
  actor.layer(1).bias.setConstant(static_cast<float>(std::atanh(model.action_for_rpm(rpm))));
  return actor;
}

}  // namespace

TEST(HoverTest, ExactHoverThrustStaysAtTheOriginAndMoreClimbsOut) {
  // Without rotor delay, disturbances, noise or initial velocities, commanding the hover
  // speed (m g = 4 K2 w^2) holds the start for a 4 s test (open loop, float rounding makes
  // it drift slowly after that); 1 % more thrust climbs out of the box and crashes.
  const QuadrotorModel model = crazyflie_model();
  MdpConfig mdp;
  mdp.rotor_delay = false;
  mdp.disturbances = false;
  mdp.observation_noise = false;
  mdp.initial_linear_velocity = 0;
  mdp.initial_angular_velocity = 0;
  const double hover_rpm = std::sqrt(model.mass * -model.gravity.z() / (4 * model.thrust_curve[2]));
  const HoverResult still = hover_test(constant_actor(mdp, model, hover_rpm), model, mdp, 8, 1, 400);
  EXPECT_EQ(still.survival, 1.0);
  EXPECT_LT(still.position_error_m, 0.01);
  EXPECT_LE(still.position_error_xy_m, still.position_error_m);
  const HoverResult climbing = hover_test(constant_actor(mdp, model, 1.01 * hover_rpm), model, mdp, 8, 1, 400);
  EXPECT_EQ(climbing.survival, 0.0);
  EXPECT_TRUE(std::isinf(climbing.position_error_m));
}

TEST(PolicyEvaluation, AHelperThreadFliesHalfTheLanesWithTheSameNumbers) {
  // 100 episodes: lanes in two unequal parts. An untrained 64-wide actor: episodes end at
  // many different steps, and the hidden layers take the kernels' every path.
  const MdpConfig mdp;
  Rng rng(5);
  nn::Mlp<float> actor({mdp.actor_observation_dim(), 64, 64, 4}, nn::Activation::fast_tanh, nn::Activation::fast_tanh);
  auto uniform = [&rng] { return rng.uniform(); };
  actor.init(uniform);
  WorkerThread helper(true), none(false);
  const EvaluationResult alone = evaluate_policy(actor, crazyflie_model(), mdp, 100, 9, &none);
  const EvaluationResult shared = evaluate_policy(actor, crazyflie_model(), mdp, 100, 9, &helper);
  EXPECT_EQ(shared.length_mean, alone.length_mean);
  EXPECT_EQ(shared.length_std, alone.length_std);
  EXPECT_EQ(shared.return_mean, alone.return_mean);
  EXPECT_EQ(shared.return_std, alone.return_std);
  EXPECT_GT(alone.length_std, 0.0);
  // The hover test of a policy that survives it, drifting from its start velocity: long
  // error sums, not zero whatever the compiler contracts.
  const QuadrotorModel model = crazyflie_model();
  const double hover_rpm = std::sqrt(model.mass * -model.gravity.z() / (4 * model.thrust_curve[2]));
  MdpConfig calm = mdp;
  calm.initial_linear_velocity = 0.2f;
  calm.initial_angular_velocity = 0;
  calm.disturbances = false;
  calm.rotor_delay = false;
  const nn::Mlp<float> hover = constant_actor(calm, model, hover_rpm);
  const HoverResult h1 = hover_test(hover, model, calm, 100, 4, 100, &none);
  const HoverResult h2 = hover_test(hover, model, calm, 100, 4, 100, &helper);
  EXPECT_GT(h1.survival, 0.0);
  EXPECT_GT(h1.position_error_m, 0.0);
  EXPECT_EQ(h2.survival, h1.survival);
  EXPECT_EQ(h2.position_error_m, h1.position_error_m);
  EXPECT_EQ(h2.position_error_xy_m, h1.position_error_xy_m);
}
