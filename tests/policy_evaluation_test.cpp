// Evaluation in pieces (what the browser's worker runs) gives evaluate_policy's numbers.
#include <gtest/gtest.h>

#include "core/rl/evaluation.hpp"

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
