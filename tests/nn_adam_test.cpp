#include "core/nn/adam.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

namespace rotorlab::nn {
namespace {

using Eigen::Index;

// One weight w and one bias b: a 1 -> 1 identity layer.
Mlp<double> scalar_net(double w, double b) {
  Mlp<double> net({1, 1}, Activation::identity, Activation::identity);
  net.layer(0).weight(0, 0) = w;
  net.layer(0).bias(0) = b;
  return net;
}

MlpGradient<double> scalar_grad(const Mlp<double>& net, double gw, double gb) {
  MlpGradient<double> g(net);
  g.layers[0].weight(0, 0) = gw;
  g.layers[0].bias(0) = gb;
  return g;
}

// lr 0.01, default betas and epsilon, weight decay 0.1 (large, to see it).
// w0 = 0.5, b0 = -0.2; gradients (gw, gb) = (0.1, -0.3), then (-0.2, 0.4).
// Step 1: c1 = 0.1, c2 = 0.001
//   m_w = 0.01, v_w = 1e-5, step = 0.01 * 0.1 / (0.1 + 1e-8) = 0.0099999990000001
//   decay = 0.5 * 0.1 / 2 = 0.025              -> w1 = 0.4650000009999999
//   m_b = -0.03, v_b = 9e-5, step = 0.01 * -0.3 / (0.3 + 1e-8) -> b1 = -0.19000000033333332
// Step 2: c1 = 0.19, c2 = 0.001999
//   m_w = -0.011, v_w = 4.999e-5, step = 0.01 * (-0.011 / 0.19) / (sqrt(4.999e-5 / 0.001999) + 1e-8)
//        = -0.0036610350388490105; decay = w1 * 0.05 = 0.02325000005
//                                              -> w2 = 0.44541103598884891551
//   m_b = 0.013, v_b = 2.4991e-4, step = 0.0019351040366357685 -> b2 = -0.19193510436996909068
TEST(NnAdam, TwoStepHandExampleWithWeightDecayOnWeightsOnly) {
  auto net = scalar_net(0.5, -0.2);
  AdamConfig config;
  config.learning_rate = 0.01;
  config.weight_decay = 0.1;
  Adam<double> adam(net, config);

  adam.step(net, scalar_grad(net, 0.1, -0.3));
  EXPECT_NEAR(net.layer(0).weight(0, 0), 0.4650000009999999, 1e-15);
  EXPECT_NEAR(net.layer(0).bias(0), -0.19000000033333332, 1e-15);
  EXPECT_EQ(adam.state().step, 1);
  EXPECT_NEAR(adam.state().first_moment.layers[0].weight(0, 0), 0.01, 1e-17);
  EXPECT_NEAR(adam.state().second_moment.layers[0].bias(0), 9e-5, 1e-19);

  adam.step(net, scalar_grad(net, -0.2, 0.4));
  EXPECT_NEAR(net.layer(0).weight(0, 0), 0.44541103598884891551, 1e-15);
  EXPECT_NEAR(net.layer(0).bias(0), -0.19193510436996909068, 1e-15);
  EXPECT_EQ(adam.state().step, 2);
}

// With zero gradients the Adam term vanishes: what remains is the decay, w *= 1 - wd/2,
// independent of the learning rate, and nothing for biases.
TEST(NnAdam, DecayIsNotScaledByLearningRateAndSkipsBiases) {
  for (double lr : {1e-3, 1.0, 50.0}) {
    auto net = scalar_net(0.8, 0.3);
    AdamConfig config;
    config.learning_rate = lr;
    config.weight_decay = 1e-4;
    Adam<double> adam(net, config);
    for (int i = 0; i < 3; ++i) adam.step(net, scalar_grad(net, 0.0, 0.0));
    EXPECT_NEAR(net.layer(0).weight(0, 0), 0.8 * std::pow(1 - 0.5e-4, 3), 1e-15) << lr;
    EXPECT_EQ(net.layer(0).bias(0), 0.3) << lr;
  }
}

// Bias correction makes the first step lr * sign(g) whatever the gradient's scale.
TEST(NnAdam, FirstStepHasLearningRateSizeForAnyGradientScale) {
  for (double g : {1e-2, 1.0, 1e4}) {
    auto net = scalar_net(0.0, 0.0);
    Adam<double> adam(net, AdamConfig{});
    adam.step(net, scalar_grad(net, g, -g));
    EXPECT_NEAR(net.layer(0).weight(0, 0), -1e-3, 1e-8) << g;  // eps / g off at most
    EXPECT_NEAR(net.layer(0).bias(0), 1e-3, 1e-8) << g;
  }
}

TEST(NnAdam, FloatFollowsDoubleOnAPaperSizedNetwork) {
  std::mt19937 rng(20);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  auto u = [&] { return u01(rng); };
  Mlp<float> net({32, 64, 64, 1}, Activation::fast_tanh, Activation::identity);
  net.init(u);
  Mlp<double> net_d({32, 64, 64, 1}, Activation::fast_tanh, Activation::identity);
  for (int l = 0; l < 3; ++l) {
    net_d.layer(l).weight = net.layer(l).weight.cast<double>();
    net_d.layer(l).bias = net.layer(l).bias.cast<double>();
  }
  Adam<float> adam(net);
  Adam<double> adam_d(net_d);
  MlpGradient<float> grad(net);
  MlpGradient<double> grad_d(net_d);
  std::normal_distribution<float> normal(0.0f, 0.1f);
  for (int step = 0; step < 5; ++step) {
    grad.for_each_parameter([&](Eigen::Map<Mlp<float>::Vector> g, ParameterKind) {
      for (Index i = 0; i < g.size(); ++i) g[i] = normal(rng);
    });
    for (int l = 0; l < 3; ++l) {
      grad_d.layers[l].weight = grad.layers[l].weight.cast<double>();
      grad_d.layers[l].bias = grad.layers[l].bias.cast<double>();
    }
    adam.step(net, grad);
    adam_d.step(net_d, grad_d);
  }
  for (int l = 0; l < 3; ++l) {
    EXPECT_LT((net.layer(l).weight.cast<double>() - net_d.layer(l).weight).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((net.layer(l).bias.cast<double>() - net_d.layer(l).bias).cwiseAbs().maxCoeff(), 1e-6);
  }
}

// End to end: forward, backward and Adam together fit y = sin(2x) on [-1.5, 1.5]. A sign
// error anywhere leaves the loss where it starts (about 0.4).
TEST(NnAdam, TrainsANetworkToFitACurve) {
  using Matrix = Mlp<float>::Matrix;
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  auto u = [&] { return u01(rng); };
  Mlp<float> net({1, 32, 32, 1}, Activation::fast_tanh, Activation::identity);
  net.init(u);
  Adam<float> adam(net, AdamConfig{});
  const Index batch = 128;
  Mlp<float>::Workspace ws(net, batch);
  Mlp<float>::Gradient grad(net);
  Matrix x(1, batch), target(1, batch), d_y(1, batch);
  const auto mse = [&] {
    for (Index j = 0; j < batch; ++j) {
      x(0, j) = -1.5f + 3.0f * float(j) / float(batch - 1);
      target(0, j) = std::sin(2.0f * x(0, j));
    }
    return (net.forward(x, ws) - target).squaredNorm() / float(batch);
  };
  const float start = mse();
  for (int step = 0; step < 3000; ++step) {
    for (Index j = 0; j < batch; ++j) {
      x(0, j) = -1.5f + 3.0f * u();
      target(0, j) = std::sin(2.0f * x(0, j));
    }
    d_y = (net.forward(x, ws) - target) * (2.0f / float(batch));
    net.backward(x, ws, d_y, grad);
    adam.step(net, grad);
  }
  const float end = mse();
  EXPECT_GT(start, 0.1f);
  EXPECT_LT(end, 2e-3f) << "from " << start;
}

TEST(NnAdam, StateEnumeratesBothMomentsAndResets) {
  Mlp<float> net({146, 64, 64, 4}, Activation::fast_tanh, Activation::fast_tanh);
  Adam<float> adam(net);
  MlpGradient<float> grad(net);
  grad.for_each_parameter([](Eigen::Map<Mlp<float>::Vector> g, ParameterKind) { g.setConstant(0.5f); });
  adam.step(net, grad);
  Index total = 0;
  int tensors = 0;
  double sum = 0;
  adam.state().for_each_tensor([&](Eigen::Map<Mlp<float>::Vector> t, ParameterKind) {
    total += t.size();
    ++tensors;
    sum += t.cast<double>().sum();
  });
  EXPECT_EQ(total, 2 * net.parameter_count());
  EXPECT_EQ(tensors, 12);
  const double n = double(net.parameter_count());
  EXPECT_NEAR(sum, n * (0.1 * 0.5) + n * (0.001 * 0.25), 1e-3);  // m = 0.05, v = 2.5e-4

  adam.reset();
  EXPECT_EQ(adam.state().step, 0);
  Mlp<float> other({146, 64, 4}, Activation::fast_tanh, Activation::fast_tanh);
  EXPECT_THROW(adam.step(net, MlpGradient<float>(other)), std::invalid_argument);
  sum = 0;
  const auto& state = std::as_const(adam).state();
  state.for_each_tensor([&](Eigen::Map<const Mlp<float>::Vector> t, ParameterKind) { sum += t.cwiseAbs().sum(); });
  EXPECT_EQ(sum, 0.0);
}

}  // namespace
}  // namespace rotorlab::nn
