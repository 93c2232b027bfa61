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

TEST(FlightBar, TheHoverScreenStopsOnlyPoliciesWellOffTheBar) {
  EXPECT_TRUE(passes_hover_screen(hover_of(1.0, 0.02)));
  EXPECT_TRUE(passes_hover_screen(hover_of(31.0 / 32, 0.03)));  // one crash in 32, 1.5x the error
  EXPECT_FALSE(passes_hover_screen(hover_of(30.0 / 32, 0.001)));
  EXPECT_FALSE(passes_hover_screen(hover_of(1.0, 0.0301)));
  EXPECT_FALSE(passes_hover_screen(HoverResult{}));  // not flown
  EXPECT_FALSE(passes_hover_screen(hover_of(0, std::numeric_limits<double>::infinity())));
}

TEST(FlightCheck, FliesEvalsEpisodesAndHoverTestNumberForNumber) {
  const MdpConfig mdp;
  const QuadrotorModel model = crazyflie_model();
  const nn::Mlp<float> actor = untrained_actor(mdp);
  FlightBar anything;  // a bar the untrained actor meets: every part of the check is flown
  anything.min_episode_length_mean = 0;
  anything.min_hover_survival = 0;
  anything.max_hover_error_xy_m = std::numeric_limits<double>::infinity();
  const FlightCheckResult whole = check_flight(actor, model, mdp, 24, 11, anything);
  const EvaluationResult e = evaluate_policy(actor, model, mdp, 24, 11);
  const HoverResult h = hover_test(actor, model, mdp, 24, 12);  // the next seed, as `eval`
  const HoverResult screen = hover_test(actor, model, mdp, 24, 13);  // fewer than 32: all 24
  EXPECT_EQ(whole.screen.episodes, 24);
  EXPECT_EQ(whole.screen.survival, screen.survival);
  EXPECT_EQ(whole.episodes.length_mean, e.length_mean);
  EXPECT_EQ(whole.episodes.return_mean, e.return_mean);
  EXPECT_EQ(whole.hover.episodes, 24);
  EXPECT_EQ(whole.hover.survival, h.survival);
  EXPECT_EQ(whole.hover.position_error_xy_m, h.position_error_xy_m);
  EXPECT_LT(whole.hover.survival, 0.5);  // an untrained actor falls
  EXPECT_TRUE(whole.flies);              // and this bar takes it

  FlightCheck pieces(actor, model, mdp, 24, 11, anything);
  int calls = 0;
  while (!pieces.advance(3)) ++calls;
  EXPECT_GT(calls, 4);  // both parts cut in pieces
  const FlightCheckResult r = pieces.result();
  EXPECT_EQ(r.episodes.length_mean, whole.episodes.length_mean);
  EXPECT_EQ(r.hover.survival, whole.hover.survival);
  EXPECT_EQ(r.hover.position_error_xy_m, whole.hover.position_error_xy_m);
  EXPECT_EQ(r.screen.position_error_xy_m, whole.screen.position_error_xy_m);
}

TEST(FlightCheck, AHoverScreenThatMissesEndsTheCheck) {
  const MdpConfig mdp;
  const FlightCheckResult r = check_flight(untrained_actor(mdp), crazyflie_model(), mdp, 256, 5);
  EXPECT_EQ(r.screen.episodes, kHoverScreenEpisodes);
  EXPECT_LT(r.screen.survival, 0.5);
  EXPECT_EQ(r.episodes.episodes, 0);
  EXPECT_EQ(r.hover.episodes, 0);
  EXPECT_FALSE(r.flies);
  const nlohmann::json j = flight_check_to_json(r);
  EXPECT_EQ(j.at("flies"), false);
  EXPECT_FALSE(j.contains("episode_length_mean"));
  EXPECT_FALSE(j.contains("hover_survival"));
  EXPECT_EQ(j.at("screen").at("hover_episodes"), kHoverScreenEpisodes);
  EXPECT_EQ(j.at("screen").at("hover_survival"), r.screen.survival);
}

TEST(FlightCheck, EpisodesThatMissTheBarSkipTheHoverTest) {
  const MdpConfig mdp;
  FlightBar hover_screen_off;  // the screen lets the untrained actor through
  hover_screen_off.min_hover_survival = 0;
  hover_screen_off.max_hover_error_xy_m = std::numeric_limits<double>::infinity();
  const FlightCheckResult r = check_flight(untrained_actor(mdp), crazyflie_model(), mdp, 16, 5, hover_screen_off);
  EXPECT_EQ(r.screen.episodes, 16);
  EXPECT_LT(r.episodes.length_mean, 480);
  EXPECT_EQ(r.hover.episodes, 0);
  EXPECT_FALSE(r.flies);
  const nlohmann::json j = flight_check_to_json(r);
  EXPECT_EQ(j.at("flies"), false);
  EXPECT_TRUE(j.contains("episode_length_mean"));
  EXPECT_FALSE(j.contains("hover_survival"));
  EXPECT_FALSE(j.contains("screen"));
}
