// The train-and-evaluate loop every driver shares: where it stops, when an evaluation is
// due, and what it evaluates.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "core/rl/td3.hpp"
#include "core/rl/training_run.hpp"

namespace rotorlab {
namespace {

TrainingConfig short_run(int64_t steps) {
  TrainingConfig c;
  c.total_steps = steps;
  c.td3.critic_warmup = 400;
  c.td3.actor_warmup = 800;
  c.td3.batch_size = 32;
  c.threads = 1;
  return c;
}

TEST(TrainingRun, StopsAtEveryMultipleOfTheIntervalAndAtTheEnd) {
  Td3 td3(short_run(2500));
  TrainingRun run(td3, 1000);
  EXPECT_EQ(run.next_evaluation(), 1000);
  std::vector<int64_t> due;
  while (!td3.finished()) {
    const int64_t before = td3.step();
    const bool evaluate = run.train(300);
    EXPECT_LE(td3.step() - before, 300);
    if (evaluate) due.push_back(td3.step());
  }
  EXPECT_EQ(due, (std::vector<int64_t>{1000, 2000, 2500}));
  EXPECT_EQ(run.next_evaluation(), 2500);
}

TEST(TrainingRun, ContinuesTheScheduleOfALaterStep) {
  Td3 td3(short_run(5000));
  td3.run(1234);  // e.g. a loaded checkpoint
  TrainingRun run(td3, 500);
  EXPECT_EQ(run.next_evaluation(), 1500);
  EXPECT_FALSE(run.train(100));
  EXPECT_TRUE(run.train(1000));
  EXPECT_EQ(td3.step(), 1500);
}

TEST(TrainingRun, EvaluatesInItsSetting) {
  Td3 td3(short_run(1000));
  const nlohmann::json overrides = {{"mdp", {{"episode_steps", 50}}}};
  const TrainingRun trained(td3, 1000), overridden(td3, 1000, evaluation_setting(td3.config(), overrides));
  const EvaluationResult whole = trained.evaluate(16, 3);
  const EvaluationResult expected = evaluate_policy(td3.policy(), td3.model(), td3.mdp(), 16, 3);
  EXPECT_EQ(whole.length_mean, expected.length_mean);
  EXPECT_EQ(whole.return_mean, expected.return_mean);
  EXPECT_LE(overridden.evaluate(16, 3).length_mean, 50);
  const auto pieces = trained.start_evaluation(16, 3);
  while (!pieces->advance(7)) {
  }
  EXPECT_EQ(pieces->result().length_mean, whole.length_mean);
}

TEST(TrainingRun, RejectsAnEmptyIntervalOrStep) {
  Td3 td3(short_run(1000));
  EXPECT_THROW(TrainingRun(td3, 0), std::invalid_argument);
  TrainingRun run(td3, 100);
  EXPECT_THROW(run.train(0), std::invalid_argument);
}

FlightCheckResult verdict(bool flies) {
  FlightCheckResult r;
  r.flies = flies;
  r.episodes.episodes = 256;
  r.episodes.length_mean = flies ? 490 : 300;
  return r;
}

EvaluationResult curve_of(double length) {
  EvaluationResult e;
  e.episodes = 32;
  e.length_mean = length;
  return e;
}

TEST(TrainingRun, UntilItFliesEndsAtTheFirstCheckThatFlies) {
  Td3 td3(short_run(5000));
  TrainingRun run(td3, 1000, true);
  ASSERT_TRUE(run.train(1000));
  EXPECT_FALSE(run.evaluated(curve_of(300)));  // below the screen: no check
  EXPECT_TRUE(run.evaluated(curve_of(495)));
  run.checked(verdict(false), 1.0);
  EXPECT_FALSE(run.finished());
  ASSERT_TRUE(run.train(1000));
  EXPECT_TRUE(run.evaluated(curve_of(499)));
  run.checked(verdict(true), 2.5);
  EXPECT_TRUE(run.finished());
  ASSERT_TRUE(run.flight().has_value());
  EXPECT_EQ(run.flight()->step, 2000);
  EXPECT_EQ(run.flight()->seconds, 2.5);
  EXPECT_FALSE(run.train(1000));  // nothing more to train
  EXPECT_EQ(td3.step(), 2000);
  EXPECT_FALSE(run.evaluated(curve_of(500)));  // flown once: no more checks
  EXPECT_EQ(run.kept_step(), 2000);  // the flying policy is the current one
}

TEST(TrainingRun, AFixedLengthRunRecordsItsFlightAndTrainsOn) {
  Td3 td3(short_run(3000));
  TrainingRun run(td3, 1000);
  run.train(1000);
  EXPECT_TRUE(run.evaluated(curve_of(490)));
  run.checked(verdict(true), 0.5);
  EXPECT_FALSE(run.finished());
  EXPECT_FALSE(run.evaluated(curve_of(490)));
  while (!run.finished()) run.train(1000);
  EXPECT_EQ(td3.step(), 3000);
  EXPECT_EQ(run.flight()->step, 1000);
  EXPECT_EQ(run.kept_step(), 3000);
}

TEST(TrainingRun, AFlightRecordReadsBackFromItsJson) {
  FlightRecord r{70000, 2.25, verdict(true)};
  r.check.hover = {256, 0.996, 0.01, 0.008};
  const FlightRecord back = flight_record_from_json(flight_record_to_json(r));
  EXPECT_EQ(back.step, 70000);
  EXPECT_EQ(back.seconds, 2.25);
  EXPECT_TRUE(back.check.flies);
  EXPECT_EQ(back.check.episodes.length_mean, 490);
  EXPECT_EQ(back.check.hover.survival, 0.996);
  EXPECT_EQ(back.check.hover.position_error_xy_m, 0.008);
  // A check whose episodes missed the bar has no hover numbers, and reads back without them.
  const FlightRecord missed = flight_record_from_json(flight_record_to_json({10000, 0.5, verdict(false)}));
  EXPECT_FALSE(missed.check.flies);
  EXPECT_EQ(missed.check.hover.episodes, 0);
  EXPECT_THROW(flight_record_from_json(nlohmann::json{{"step", 1}}), nlohmann::json::exception);
}

TEST(TrainingRun, ARunThatNeverFliesKeepsItsBestCurvesPolicy) {
  Td3 td3(short_run(3000));
  TrainingRun run(td3, 1000, true);
  run.train(1000);
  run.evaluated(curve_of(120));
  run.train(1000);
  run.evaluated(curve_of(200));
  const nn::Mlp<float> best = td3.policy();
  run.train(1000);
  run.evaluated(curve_of(150));
  EXPECT_TRUE(run.finished());
  EXPECT_FALSE(run.flight().has_value());
  EXPECT_EQ(run.kept_step(), 2000);
  for (int l = 0; l < best.layer_count(); ++l) {
    EXPECT_EQ(run.kept_policy().layer(l).weight, best.layer(l).weight);
    EXPECT_EQ(run.kept_policy().layer(l).bias, best.layer(l).bias);
  }
  EXPECT_FALSE(run.kept_policy().layer(0).weight == td3.policy().layer(0).weight);
}

}  // namespace
}  // namespace rotorlab
