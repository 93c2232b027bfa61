// SAC: its squashed Gaussian's gradient against finite differences, determinism on one
// thread or two, checkpoints that resume bit for bit, the deployed squashed mean in the
// firmware header, and a short run that must learn.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>

#include "core/nn/policy_header.hpp"
#include "core/rl/checkpoint.hpp"
#include "core/rl/evaluation.hpp"
#include "core/rl/policy_export.hpp"
#include "core/rl/sac.hpp"
#include "core/rl/squashed_gaussian.hpp"

#include "tests/nn_test_support.hpp"

using namespace rotorlab;

namespace {

TrainingConfig small_sac(uint64_t seed) {
  TrainingConfig c;
  c.algorithm = Algorithm::sac;
  c.activation = nn::Activation::tanh;
  c.total_steps = 6000;
  c.sac.critic_warmup = 1000;
  c.sac.actor_warmup = 2000;
  c.sac.batch_size = 64;
  c.seed = seed;
  return c;
}

using nn::test::parameters;

const Sac& as_sac(const Trainer& trainer) { return dynamic_cast<const Sac&>(trainer); }

}  // namespace

TEST(SquashedGaussian, BackwardIsTheGradientOfTheSampledLoss) {
  // L = sum_k (c . a_k + d log pi_k) for fixed noise: dL/d(outputs) against central
  // differences, at means and spreads that keep u where float resolves tanh's slope.
  const squashed_gaussian::Bounds bounds{-5.0f, 2.0f};
  Rng rng(7, 0);
  const int n = 5;
  Eigen::MatrixXf out(8, n), eps(4, n), actions(4, n), d_actions(4, n), d_out(8, n);
  Eigen::VectorXf log_prob(n), d_log_prob(n);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 4; ++i) {
      out(i, k) = rng.uniform(-1.2f, 1.2f);
      out(4 + i, k) = rng.uniform(-1.0f, 0.0f);  // std 0.02 to 0.2
      eps(i, k) = rng.normal();
    }
  Eigen::VectorXf c(4);
  c << 0.7f, -1.3f, 0.4f, 2.0f;
  for (int k = 0; k < n; ++k) {
    d_actions.col(k) = c;
    d_log_prob[k] = 0.3f + 0.1f * static_cast<float>(k);
  }
  const auto loss = [&](const Eigen::MatrixXf& o) {
    Eigen::MatrixXf a(4, n);
    Eigen::VectorXf lp(n);
    squashed_gaussian::sample(o, eps, bounds, a, lp);
    double l = 0;
    for (int k = 0; k < n; ++k) l += static_cast<double>(c.dot(a.col(k))) + static_cast<double>(d_log_prob[k]) * lp[k];
    return l;
  };
  squashed_gaussian::sample(out, eps, bounds, actions, log_prob);
  squashed_gaussian::backward(out, eps, bounds, actions, d_actions, d_log_prob, d_out);
  const float h = 1e-3f;
  for (int k = 0; k < n; ++k)
    for (int r = 0; r < 8; ++r) {
      Eigen::MatrixXf plus = out, minus = out;
      plus(r, k) += h;
      minus(r, k) -= h;
      const double numeric = (loss(plus) - loss(minus)) / (2.0 * h);
      EXPECT_NEAR(d_out(r, k), numeric, 2e-3 * std::max(1.0, std::abs(numeric))) << "output " << r << ", sample " << k;
    }
}

TEST(SquashedGaussian, LogProbabilityIsTheDensityOfTheSquashedAction) {
  // One action: the density of a = tanh(u), u ~ N(m, s^2), is N(u) / (1 - a^2).
  const squashed_gaussian::Bounds bounds{-5.0f, 2.0f};
  Eigen::MatrixXf out(8, 1), eps(4, 1), a(4, 1);
  Eigen::VectorXf lp(1);
  out << 0.3f, -0.2f, 0.0f, 0.5f, 0.1f, -0.4f, 0.2f, 0.0f;
  eps << 0.5f, -1.0f, 0.2f, 1.5f;
  squashed_gaussian::sample(out, eps, bounds, a, lp);
  double expected = 0;
  for (int i = 0; i < 4; ++i) {
    const double s = std::exp(static_cast<double>(bounds.log_std(out(4 + i, 0))));
    const double u = out(i, 0) + s * eps(i, 0);
    const double density = std::exp(-0.5 * eps(i, 0) * eps(i, 0)) / (s * std::sqrt(2 * M_PI));
    expected += std::log(density / (1 - std::tanh(u) * std::tanh(u)));
    EXPECT_NEAR(a(i, 0), std::tanh(u), 1e-6);
  }
  EXPECT_NEAR(lp[0], expected, 1e-4);
}

TEST(Sac, SameSeedSameRunOnOneThreadOrTwo) {
  TrainingConfig c = small_sac(7);
  Sac a(c), b(c);
  c.threads = 1;
  Sac serial(c);
  a.run(6000);
  b.run(6000);
  serial.run(6000);
  EXPECT_EQ(parameters(a.actor()), parameters(b.actor()));
  EXPECT_EQ(parameters(a.actor()), parameters(serial.actor()));
  EXPECT_EQ(a.temperature(), serial.temperature());
  EXPECT_NE(a.temperature(), c.sac.initial_temperature);  // it was learned
  Sac other(small_sac(8));
  other.run(6000);
  EXPECT_NE(parameters(a.actor()), parameters(other.actor()));
}

TEST(Sac, ResumesBitForBitFromACheckpoint) {
  const TrainingConfig c = small_sac(3);
  Sac straight(c);
  straight.run(6000);
  Sac first(c);
  first.run(3500);
  const std::string path = testing::TempDir() + "/sac_checkpoint_" + std::to_string(::getpid());
  save_checkpoint(first, path);
  auto resumed = load_checkpoint(path);
  EXPECT_EQ(resumed->step(), 3500);
  resumed->run(2500);
  EXPECT_EQ(parameters(as_sac(*resumed).actor()), parameters(straight.actor()));
  EXPECT_EQ(parameters(resumed->policy()), parameters(straight.policy()));
  EXPECT_EQ(as_sac(*resumed).temperature(), straight.temperature());
  std::remove(path.c_str());
}

TEST(Sac, DeploysTheSquashedMeanAndTheHeaderFliesIt) {
  Sac sac(small_sac(5));
  sac.run(4000);
  const std::vector<float>& obs = sac.observation();
  const Eigen::Map<const Eigen::MatrixXf> input(obs.data(), static_cast<Eigen::Index>(obs.size()), 1);
  nn::MlpWorkspace<float> ws(sac.actor(), 1);
  const Eigen::MatrixXf out = sac.actor().forward(input, ws);
  float action[4];
  sac.act(obs.data(), 1, action);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(action[i], std::tanh(out(i, 0)), 1e-6) << i;
  // The header's own forward pass gives the same action (the contract TD3's follows).
  const std::string header = export_policy_header(sac);
  EXPECT_NE(header.find(" * Training run: sac, seed "), std::string::npos);  // the file says what trained it
  const PolicyHeaderInfo info = read_policy_header(header);
  EXPECT_EQ(info.activation, PolicyActivation::tanh);
  EXPECT_EQ(info.algorithm, "sac");
  const std::vector<float> header_action = policy_header_forward(info, obs.data(), obs.size());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(header_action[static_cast<size_t>(i)], action[i], 1e-5) << i;
}

TEST(Sac, ShortRunLearnsToStayUpLonger) {
  // 60k steps of the SAC defaults: the episode length must clearly improve on the
  // untrained policy (about 40 steps), as TD3's short run must.
  TrainingConfig c;
  c.algorithm = Algorithm::sac;
  c.activation = nn::Activation::tanh;
  c.total_steps = 60000;
  Sac sac(c);
  const double before = evaluate_policy(sac.policy(), sac.model(), c.mdp, 128, 3).length_mean;
  sac.run(60000);
  const double after = evaluate_policy(sac.policy(), sac.model(), c.mdp, 128, 3).length_mean;
  std::printf("episode length: %.1f untrained, %.1f after 60k steps\n", before, after);
  EXPECT_GT(after, 1.5 * before);
}
