// The one definition of "it flies": the bar's edges, the screen, and the check flying
// exactly what `rotorlab eval` flies (its episodes and seeds), whole or in pieces.
#include <gtest/gtest.h>

#include <limits>

#include "core/rl/flight_check.hpp"
#include "core/util/random.hpp"

using namespace rotorlab;

namespace {

EvaluationResult episodes_of(double length) {
  EvaluationResult e;
  e.episodes = 256;
  e.length_mean = length;
  return e;
}

HoverResult hover_of(double survival, double xy) {
  HoverResult h;
  h.episodes = 256;
  h.survival = survival;
  h.position_error_xy_m = xy;
  h.position_error_m = xy;
  return h;
}

nn::Mlp<float> untrained_actor(const MdpConfig& mdp) {
  Rng rng(3);
  nn::Mlp<float> actor({mdp.actor_observation_dim(), 16, 4}, nn::Activation::fast_tanh, nn::Activation::fast_tanh);
  auto uniform = [&rng] { return rng.uniform(); };
  actor.init(uniform);
  return actor;
}

}  // namespace

TEST(FlightBar, EachCriterionAloneFailsAPolicy) {
  EXPECT_TRUE(meets_flight_bar(episodes_of(480), hover_of(0.99, 0.02)));
  EXPECT_FALSE(meets_flight_bar(episodes_of(479.9), hover_of(1.0, 0.001)));
  EXPECT_FALSE(meets_flight_bar(episodes_of(500), hover_of(0.989, 0.001)));
  EXPECT_FALSE(meets_flight_bar(episodes_of(500), hover_of(1.0, 0.0201)));
  EXPECT_FALSE(meets_flight_bar(episodes_of(500), HoverResult{}));  // no hover test flown
  EXPECT_FALSE(meets_flight_bar(episodes_of(500), hover_of(0, std::numeric_limits<double>::infinity())));
}

TEST(FlightBar, TheScreenLetsThroughCurvesJustShortOfTheBar) {
  EXPECT_TRUE(passes_flight_screen(episodes_of(500)));
  EXPECT_TRUE(passes_flight_screen(episodes_of(470)));
  EXPECT_FALSE(passes_flight_screen(episodes_of(469)));
  EXPECT_FALSE(passes_flight_screen(episodes_of(42)));
}

TEST(FlightCheck, FliesEvalsEpisodesAndHoverTestNumberForNumber) {
  const MdpConfig mdp;
  const QuadrotorModel model = crazyflie_model();
  const nn::Mlp<float> actor = untrained_actor(mdp);
  FlightBar always_hover;  // fly the hover test whatever the episodes gave
  always_hover.min_episode_length_mean = 0;
  const FlightCheckResult whole = check_flight(actor, model, mdp, 24, 11, always_hover);
  const EvaluationResult e = evaluate_policy(actor, model, mdp, 24, 11);
  const HoverResult h = hover_test(actor, model, mdp, 24, 12);  // the next seed, as `eval`
  EXPECT_EQ(whole.episodes.length_mean, e.length_mean);
  EXPECT_EQ(whole.episodes.return_mean, e.return_mean);
  EXPECT_EQ(whole.hover.episodes, 24);
  EXPECT_EQ(whole.hover.survival, h.survival);
  EXPECT_EQ(whole.hover.position_error_xy_m, h.position_error_xy_m);
  EXPECT_FALSE(whole.flies);  // an untrained actor falls

  FlightCheck pieces(actor, model, mdp, 24, 11, always_hover);
  int calls = 0;
  while (!pieces.advance(3)) ++calls;
  EXPECT_GT(calls, 4);  // both parts cut in pieces
  const FlightCheckResult r = pieces.result();
  EXPECT_EQ(r.episodes.length_mean, whole.episodes.length_mean);
  EXPECT_EQ(r.hover.survival, whole.hover.survival);
  EXPECT_EQ(r.hover.position_error_xy_m, whole.hover.position_error_xy_m);
}

TEST(FlightCheck, EpisodesThatMissTheBarSkipTheHoverTest) {
  const MdpConfig mdp;
  const FlightCheckResult r = check_flight(untrained_actor(mdp), crazyflie_model(), mdp, 16, 5);
  EXPECT_LT(r.episodes.length_mean, 480);
  EXPECT_EQ(r.hover.episodes, 0);
  EXPECT_FALSE(r.flies);
  const nlohmann::json j = flight_check_to_json(r);
  EXPECT_EQ(j.at("flies"), false);
  EXPECT_FALSE(j.contains("hover_survival"));
}
