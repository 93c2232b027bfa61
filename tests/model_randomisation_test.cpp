// Domain randomisation and perturbed models (core/mdp/model_randomisation.hpp), and how the
// environment, the critic's input and `eval --perturb` use them.
#include <gtest/gtest.h>

#include <cmath>

#include "core/mdp/batch_environment.hpp"
#include "core/mdp/environment.hpp"
#include "core/mdp/model_randomisation.hpp"
#include "core/rl/perturbed_evaluation.hpp"
#include "core/sim/model_presets.hpp"
#include "mdp_test_support.hpp"

using namespace rotorlab;

namespace {

MdpConfig randomised(float spread) {
  MdpConfig c;
  c.randomisation = {spread, spread, spread, spread, spread, spread, true};
  return c;
}

}  // namespace

TEST(ModelRandomisation, FactorsStayWithinTheirSpreadAndCoverIt) {
  Rng rng(1);
  const ModelFactors spreads = {0.1f, 0.2f, 0.2f, 0.2f, 0.3f, 0.05f, 0.4f, 0.15f};
  ModelFactors low, high;
  low.fill(2);
  high.fill(0);
  for (int n = 0; n < 4000; ++n) {
    const ModelFactors f = draw_model_factors(spreads, rng);
    for (int i = 0; i < kRandomisedFactors; ++i) {
      ASSERT_GE(f[i], 1 - spreads[i]);
      ASSERT_LE(f[i], 1 + spreads[i]);
      low[i] = std::min(low[i], f[i]);
      high[i] = std::max(high[i], f[i]);
    }
  }
  for (int i = 0; i < kRandomisedFactors; ++i) {
    EXPECT_LT(low[i], 1 - 0.95f * spreads[i]);
    EXPECT_GT(high[i], 1 + 0.95f * spreads[i]);
  }
}

TEST(ModelRandomisation, NoSpreadDrawsNothing) {
  // Without randomisation a run consumes exactly the random numbers it always did.
  Rng a(5), b(5);
  const ModelFactors f = draw_model_factors(randomisation_spreads(RandomisationConfig{}), a);
  for (float x : f) EXPECT_EQ(x, 1.0f);
  EXPECT_TRUE(a == b);
}

TEST(ModelRandomisation, FactorsScaleTheirParameters) {
  const QuadrotorModel m = model_preset("crazyflie_brushless");
  QuadrotorModel out = m;
  const ModelFactors f = {1.1f, 0.9f, 1.2f, 0.8f, 0.85f, 1.05f, 1.3f, 0.95f};
  apply_model_factors(m, f, out);
  // The factors are floats: agreement to float precision.
  const auto near = [](double value, double expected) { EXPECT_NEAR(value / expected, 1.0, 1e-6); };
  near(out.mass, m.mass * 1.1);
  near(out.inertia(0, 0), m.inertia(0, 0) * 0.9);
  near(out.inertia(1, 1), m.inertia(1, 1) * 1.2);
  near(out.inertia(2, 2), m.inertia(2, 2) * 0.8);
  near(out.thrust(15000), m.thrust(15000) * 0.85);
  near(out.torque_constant, m.torque_constant * 1.05);
  near(out.motor_time_constant, m.motor_time_constant * 1.3);
  near(out.rotors[2].position.x(), m.rotors[2].position.x() * 0.95);
  EXPECT_EQ(out.rpm_max, m.rpm_max);
  EXPECT_EQ(out.name, m.name);
}

TEST(ModelRandomisation, EachEpisodeFliesItsOwnModelAndTheCriticSeesIt) {
  const QuadrotorModel m = crazyflie_model();
  const MdpConfig c = randomised(0.2f);
  EXPECT_EQ(c.privileged_observation_dim(), 28 + 3 + kRandomisedFactors);  // the paper's 28, the integral's shift
  EXPECT_EQ(c.actor_observation_dim(), MdpConfig{}.actor_observation_dim());  // the actor sees no more
  Environment env(m, c);
  Rng rng(3);
  std::vector<float> privileged(c.privileged_observation_dim());
  double previous_mass = 0;
  for (int episode = 0; episode < 20; ++episode) {
    env.reset(rng);
    const QuadrotorModel& e = env.episode_model();
    EXPECT_NE(e.mass, previous_mass);
    previous_mass = e.mass;
    env.write_privileged(privileged.data());
    const float* factors = privileged.data() + 31;  // the last values
    // The critic's values say the draw: mass factor = 1 + 0.2 * value.
    EXPECT_NEAR(e.mass, m.mass * (1 + 0.2 * factors[0]), 1e-9);
    EXPECT_NEAR(e.motor_time_constant, m.motor_time_constant * (1 + 0.2 * factors[6]), 1e-7);
    for (int i = 0; i < kRandomisedFactors; ++i) EXPECT_LE(std::abs(factors[i]), 1.0f);
  }
  // The drawn model is the one flown: a heavier drone falls faster at the same thrust.
  MdpConfig heavy = c;
  heavy.randomisation = {0.3f, 0, 0, 0, 0, 0, true};
  Environment a(m, heavy);
  Rng r(11);
  a.reset(r);
  a.reset(level_start(0, 0, 0, m));
  const float action = static_cast<float>(hover_action(m));
  const float actions[4] = {action, action, action, action};
  for (int t = 0; t < 10; ++t) a.step(actions, heavy.reward.weights.target);
  const double expected_acceleration = 9.81 * (m.mass / a.episode_model().mass - 1);
  EXPECT_NEAR(a.state().linear_velocity()[2], expected_acceleration * 0.1, 2e-4);
}

TEST(ModelRandomisation, ThePrivilegedSwitchHidesTheDrawFromTheCritic) {
  MdpConfig c = randomised(0.2f);
  c.randomisation.privileged = false;
  EXPECT_EQ(c.privileged_observation_dim(), 28 + 3);  // the paper's 28 and the integral's shift
}

TEST(ModelRandomisation, TheBatchRefusesPerEpisodeModels) {
  EXPECT_THROW(BatchEnvironment(crazyflie_model(), randomised(0.1f), 4, 1), std::invalid_argument);
  // Evaluations fly the exact model: the paper's conditions switch the draws off.
  EXPECT_FALSE(under_paper_conditions(randomised(0.1f)).randomisation.any());
}

TEST(ModelRandomisation, PerturbedEvaluationIsRepeatableAndZeroSpreadIsTheModel) {
  Rng zero(9);
  const QuadrotorModel m = crazyflie_model();
  EXPECT_EQ(perturbed_model(m, 0.0f, zero).mass, m.mass);
  // A random actor: the evaluation of a given policy gives the same numbers every time.
  nn::Mlp<float> actor({MdpConfig{}.actor_observation_dim(), 8, 4}, nn::Activation::tanh, nn::Activation::tanh);
  Rng init(2);
  auto uniform = [&] { return init.uniform(); };
  actor.init(uniform);
  const MdpConfig mdp = under_paper_conditions(MdpConfig{});
  const PerturbedEvaluation a = evaluate_perturbed(actor, m, mdp, 0.2f, 3, 4, 7);
  const PerturbedEvaluation b = evaluate_perturbed(actor, m, mdp, 0.2f, 3, 4, 7);
  EXPECT_EQ(a.hover_survival, b.hover_survival);
  EXPECT_EQ(a.episode_length_mean, b.episode_length_mean);
  EXPECT_EQ(a.models, 3);
  EXPECT_LE(a.worst_model_hover_survival, a.hover_survival);
  EXPECT_GT(a.episode_length_mean, 0);
}
