#include "core/nn/mlp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "tests/nn_test_support.hpp"

namespace rotorlab::nn {
namespace {

using Eigen::Index;

template <typename Scalar>
using MlpMatrix = typename Mlp<Scalar>::Matrix;

using test::random_matrix;

template <typename Scalar>
Mlp<Scalar> random_mlp(const std::vector<int>& sizes, Activation hidden, Activation output,
                       std::mt19937& rng) {
  Mlp<Scalar> net(sizes, hidden, output);
  std::uniform_real_distribution<float> dist(0.0f, 1.0f);
  auto u = [&] { return dist(rng); };
  net.init(u);
  return net;
}

// Plain loops, one sample at a time, in double.
template <typename Scalar>
Eigen::MatrixXd reference_forward(const Mlp<Scalar>& net, const MlpMatrix<Scalar>& input) {
  Eigen::MatrixXd out(net.output_size(), input.cols());
  for (Index j = 0; j < input.cols(); ++j) {
    std::vector<double> x(input.col(j).data(), input.col(j).data() + input.rows());
    for (int l = 0; l < net.layer_count(); ++l) {
      const auto& layer = net.layer(l);
      std::vector<double> y(layer.output_size());
      for (Index i = 0; i < layer.output_size(); ++i) {
        double z = layer.bias[i];
        for (Index k = 0; k < layer.input_size(); ++k) z += double(layer.weight(i, k)) * x[k];
        y[i] = activate(layer.activation, z);
      }
      x = y;
    }
    for (Index i = 0; i < net.output_size(); ++i) out(i, j) = x[i];
  }
  return out;
}

TEST(NnMlp, ShapesAndParameterCountOfThePaperNetworks) {
  const Mlp<float> actor({146, 64, 64, 4}, Activation::fast_tanh, Activation::fast_tanh);
  const Mlp<float> critic({32, 64, 64, 1}, Activation::fast_tanh, Activation::identity);
  EXPECT_EQ(actor.parameter_count(), 146 * 64 + 64 + 64 * 64 + 64 + 64 * 4 + 4);
  EXPECT_EQ(actor.parameter_count(), 13828);
  EXPECT_EQ(critic.parameter_count(), 32 * 64 + 64 + 64 * 64 + 64 + 64 + 1);
  EXPECT_EQ(actor.sizes(), (std::vector<int>{146, 64, 64, 4}));
  EXPECT_EQ(actor.layer_count(), 3);
  EXPECT_EQ(actor.input_size(), 146);
  EXPECT_EQ(critic.output_size(), 1);
  EXPECT_EQ(actor.layer(1).activation, Activation::fast_tanh);
  EXPECT_EQ(critic.layer(1).activation, Activation::fast_tanh);
  EXPECT_EQ(critic.layer(2).activation, Activation::identity);
}

TEST(NnMlp, ForwardMatchesPlainLoopsForAnyBatchUpToTheWorkspace) {
  std::mt19937 rng(10);
  const auto net = random_mlp<float>({146, 64, 64, 4}, Activation::fast_tanh, Activation::tanh, rng);
  Mlp<float>::Workspace ws(net, 256);
  for (Index batch : {1, 7, 256}) {
    const MlpMatrix<float> x = random_matrix<float>(146, batch, 1.5, rng);
    const MlpMatrix<float> y = net.forward(x, ws);
    ASSERT_EQ(y.rows(), 4);
    ASSERT_EQ(y.cols(), batch);
    EXPECT_EQ(ws.batch(), batch);
    EXPECT_LT((y.cast<double>() - reference_forward(net, x)).cwiseAbs().maxCoeff(), 2e-5) << batch;
  }
}

TEST(NnMlp, ForwardReadsInputBlocksInPlace) {
  std::mt19937 rng(11);
  const auto net = random_mlp<float>({32, 64, 64, 1}, Activation::fast_tanh, Activation::identity, rng);
  Mlp<float>::Workspace ws(net, 16);
  const MlpMatrix<float> big = random_matrix<float>(40, 20, 1.0, rng);
  const MlpMatrix<float> x = big.block(3, 2, 32, 16);
  const MlpMatrix<float> from_block = net.forward(big.block(3, 2, 32, 16), ws);
  const MlpMatrix<float> from_copy = net.forward(x, ws);
  EXPECT_EQ((from_block - from_copy).cwiseAbs().maxCoeff(), 0.0f);
}

// The evaluations' environments hold their batch feature-major (a row per feature, a
// stride of the batch's width): forward_transposed reads it there, with forward's numbers.
TEST(NnMlp, ForwardOfATransposedBatchEqualsForward) {
  std::mt19937 rng(13);
  const auto net = random_mlp<float>({146, 64, 64, 4}, Activation::fast_tanh, Activation::tanh, rng);
  Mlp<float>::Workspace ws(net, 256);
  const MlpMatrix<float> rows = random_matrix<float>(256, 146, 1.5, rng);  // lanes x features
  for (Index batch : {1, 16, 100, 240}) {
    const Index first = 256 - batch;
    const MlpMatrix<float> x = rows.middleRows(first, batch).transpose();
    const MlpMatrix<float> want = net.forward(x, ws);
    const MlpMatrix<float> got = net.forward_transposed(rows.middleRows(first, batch), ws);
    EXPECT_EQ((got - want).cwiseAbs().maxCoeff(), 0.0f) << batch;
  }
  EXPECT_THROW(net.forward_transposed(rows.leftCols(145), ws), std::invalid_argument);
}

// L = sum(r .* net(x)); every parameter gradient and the input gradient against central
// differences, in double, for the actor's and the critic's activation patterns.
void check_gradients(Activation hidden, Activation output) {
  using M = MlpMatrix<double>;
  std::mt19937 rng(12);
  const std::vector<int> sizes{6, 20, 17, 5};  // rows that take every kernel path
  auto net = random_mlp<double>(sizes, hidden, output, rng);
  const Index batch = 3;
  const M x = random_matrix<double>(6, batch, 2.0, rng);
  const M r = random_matrix<double>(5, batch, 1.0, rng);
  Mlp<double>::Workspace ws(net, batch);
  const auto loss = [&](const M& input) {
    Mlp<double>::Workspace w(net, batch);
    return (net.forward(input, w).array() * r.array()).sum();
  };

  net.forward(x, ws);
  Mlp<double>::Gradient grad(net);
  M d_x(6, batch);
  net.backward(x, ws, r, grad, d_x);

  const double h = 1e-6, tolerance = 1e-7;
  int checked = 0;
  for (int l = 0; l < net.layer_count(); ++l) {
    auto probe = [&](double& value) {
      const double saved = value;
      value = saved + h;
      const double plus = loss(x);
      value = saved - h;
      const double minus = loss(x);
      value = saved;
      return (plus - minus) / (2 * h);
    };
    auto& layer = net.layer(l);
    for (Index i = 0; i < layer.weight.size(); ++i, ++checked)
      EXPECT_NEAR(grad.layers[l].weight.data()[i], probe(layer.weight.data()[i]), tolerance)
          << "layer " << l << " weight " << i;
    for (Index i = 0; i < layer.bias.size(); ++i, ++checked)
      EXPECT_NEAR(grad.layers[l].bias[i], probe(layer.bias[i]), tolerance)
          << "layer " << l << " bias " << i;
  }
  EXPECT_EQ(checked, net.parameter_count());
  M x_probe = x;
  for (Index i = 0; i < x.size(); ++i) {
    const double saved = x_probe.data()[i];
    x_probe.data()[i] = saved + h;
    const double plus = loss(x_probe);
    x_probe.data()[i] = saved - h;
    const double minus = loss(x_probe);
    x_probe.data()[i] = saved;
    EXPECT_NEAR(d_x.data()[i], (plus - minus) / (2 * h), tolerance) << "input " << i;
  }
}

TEST(NnMlp, GradientsMatchCentralDifferencesFastTanhHiddenTanhOutput) {
  check_gradients(Activation::fast_tanh, Activation::tanh);
}
TEST(NnMlp, GradientsMatchCentralDifferencesFastTanhHiddenFastTanhOutput) {
  check_gradients(Activation::fast_tanh, Activation::fast_tanh);
}
TEST(NnMlp, GradientsMatchCentralDifferencesTanhHiddenLinearOutput) {
  check_gradients(Activation::tanh, Activation::identity);
}
TEST(NnMlp, GradientsMatchCentralDifferencesLinearHiddenFastTanhOutput) {
  check_gradients(Activation::identity, Activation::fast_tanh);
}

// The float path at the paper's sizes: central differences in float with a loose
// tolerance, on a sample of parameters and inputs.
TEST(NnMlp, FloatGradientsMatchCentralDifferencesLoosely) {
  using M = MlpMatrix<float>;
  std::mt19937 rng(13);
  auto net = random_mlp<float>({32, 64, 64, 1}, Activation::fast_tanh, Activation::identity, rng);
  const Index batch = 256;
  const M x = random_matrix<float>(32, batch, 1.0, rng);
  const M r = random_matrix<float>(1, batch, 1.0 / batch, rng);
  Mlp<float>::Workspace ws(net, batch), probe_ws(net, batch);
  const auto loss = [&](const M& input) {
    return double((net.forward(input, probe_ws).array() * r.array()).sum());
  };
  net.forward(x, ws);
  Mlp<float>::Gradient grad(net);
  M d_x(32, batch);
  net.backward(x, ws, r, grad, d_x);

  const float h = 1e-2f;
  const auto central = [&](float& value, const M& input) {
    const float saved = value;
    value = saved + h;
    const double plus = loss(input);
    value = saved - h;
    const double minus = loss(input);
    value = saved;
    return (plus - minus) / (2.0 * double(h));
  };
  std::uniform_int_distribution<int> pick(0, 1 << 30);
  for (int l = 0; l < net.layer_count(); ++l) {
    auto& layer = net.layer(l);
    for (int n = 0; n < 20; ++n) {
      const Index i = pick(rng) % layer.weight.size();
      const double want = central(layer.weight.data()[i], x);
      EXPECT_NEAR(grad.layers[l].weight.data()[i], want, 2e-3 + 0.05 * std::abs(want))
          << "layer " << l << " weight " << i;
      const Index b = pick(rng) % layer.bias.size();
      const double want_b = central(layer.bias[b], x);
      EXPECT_NEAR(grad.layers[l].bias[b], want_b, 2e-3 + 0.05 * std::abs(want_b))
          << "layer " << l << " bias " << b;
    }
  }
  M x_probe = x;
  for (int n = 0; n < 20; ++n) {
    const Index i = pick(rng) % x.size();
    const double want = central(x_probe.data()[i], x_probe);
    EXPECT_NEAR(d_x.data()[i], want, 2e-4 + 0.05 * std::abs(want)) << "input " << i;
  }
}

TEST(NnMlp, FloatGradientsAgreeWithDoubleAtActorSize) {
  std::mt19937 rng(14);
  const auto net = random_mlp<float>({146, 64, 64, 4}, Activation::fast_tanh, Activation::fast_tanh, rng);
  Mlp<double> net_d({146, 64, 64, 4}, Activation::fast_tanh, Activation::fast_tanh);
  for (int l = 0; l < 3; ++l) {
    net_d.layer(l).weight = net.layer(l).weight.cast<double>();
    net_d.layer(l).bias = net.layer(l).bias.cast<double>();
  }
  const MlpMatrix<float> x = random_matrix<float>(146, 256, 1.0, rng);
  const MlpMatrix<float> r = random_matrix<float>(4, 256, 1.0, rng);
  Mlp<float>::Workspace ws(net, 256);
  Mlp<double>::Workspace ws_d(net_d, 256);
  Mlp<float>::Gradient grad(net);
  Mlp<double>::Gradient grad_d(net_d);
  MlpMatrix<float> d_x(146, 256);
  MlpMatrix<double> d_x_d(146, 256);
  const MlpMatrix<double> x_d = x.cast<double>(), r_d = r.cast<double>();
  net.forward(x, ws);
  net.backward(x, ws, r, grad, d_x);
  net_d.forward(x_d, ws_d);
  net_d.backward(x_d, ws_d, r_d, grad_d, d_x_d);
  const auto rel = [](const auto& a, const auto& b) { return (a.template cast<double>() - b).norm() / b.norm(); };
  for (int l = 0; l < 3; ++l) {
    EXPECT_LT(rel(grad.layers[l].weight, grad_d.layers[l].weight), 1e-5) << l;
    EXPECT_LT(rel(grad.layers[l].bias, grad_d.layers[l].bias), 1e-5) << l;
  }
  EXPECT_LT(rel(d_x, d_x_d), 1e-5);
}

TEST(NnMlp, GradientIsOverwrittenNotAccumulated) {
  std::mt19937 rng(15);
  const auto net = random_mlp<float>({32, 64, 64, 1}, Activation::fast_tanh, Activation::identity, rng);
  const MlpMatrix<float> x = random_matrix<float>(32, 64, 1.0, rng);
  const MlpMatrix<float> r = random_matrix<float>(1, 64, 1.0, rng);
  Mlp<float>::Workspace ws(net, 64);
  Mlp<float>::Gradient once(net), twice(net);
  net.forward(x, ws);
  net.backward(x, ws, r, once);
  net.backward(x, ws, r, twice);
  net.backward(x, ws, r, twice);
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ((once.layers[l].weight - twice.layers[l].weight).cwiseAbs().maxCoeff(), 0.0f);
    EXPECT_EQ((once.layers[l].bias - twice.layers[l].bias).cwiseAbs().maxCoeff(), 0.0f);
  }
}

// What the actor loss uses: dQ/d(action rows) of the critic, without parameter gradients.
TEST(NnMlp, BackwardInputOfActionRowsEqualsThoseRowsOfTheFullInputGradient) {
  std::mt19937 rng(16);
  const auto critic = random_mlp<float>({32, 64, 64, 1}, Activation::fast_tanh, Activation::identity, rng);
  const MlpMatrix<float> x = random_matrix<float>(32, 256, 1.0, rng);
  const MlpMatrix<float> d_q = MlpMatrix<float>::Constant(1, 256, -1.0f / 256);
  Mlp<float>::Workspace ws(critic, 256);
  Mlp<float>::Gradient grad(critic);
  MlpMatrix<float> full(32, 256), actions(4, 256);
  critic.forward(x, ws);
  critic.backward(x, ws, d_q, grad, full);
  critic.backward_input(ws, d_q, actions, 28);
  EXPECT_LT((actions - full.bottomRows(4)).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_GT(actions.cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(NnMlp, ShapeErrorsThrowInsteadOfOverrunningTheWorkspace) {
  std::mt19937 rng(22);
  const auto net = random_mlp<float>({32, 64, 64, 1}, Activation::fast_tanh, Activation::identity, rng);
  Mlp<float>::Workspace ws(net, 8);
  Mlp<float>::Gradient grad(net);
  EXPECT_THROW(net.forward(MlpMatrix<float>::Zero(32, 9), ws), std::invalid_argument);
  EXPECT_THROW(net.forward(MlpMatrix<float>::Zero(31, 8), ws), std::invalid_argument);
  const MlpMatrix<float> x = MlpMatrix<float>::Zero(32, 8);
  net.forward(x, ws);
  EXPECT_THROW(net.backward(x, ws, MlpMatrix<float>::Zero(1, 7), grad), std::invalid_argument);
  const auto other = random_mlp<float>({32, 64, 63, 1}, Activation::fast_tanh, Activation::identity, rng);
  Mlp<float>::Gradient wrong(other);
  EXPECT_THROW(net.backward(x, ws, MlpMatrix<float>::Zero(1, 8), wrong), std::invalid_argument);
  auto target = net;
  EXPECT_THROW(polyak_update(target, other, 0.5f), std::invalid_argument);
  EXPECT_THROW(copy_parameters(target, other), std::invalid_argument);
  MlpMatrix<float> d_action(4, 8);
  EXPECT_THROW(net.backward_input(ws, MlpMatrix<float>::Zero(1, 8), d_action, 29), std::invalid_argument);
  EXPECT_NO_THROW(net.backward_input(ws, MlpMatrix<float>::Zero(1, 8), d_action, 28));
}

TEST(NnMlp, PolyakUpdateBlendsTowardsTheSource) {
  std::mt19937 rng(17);
  const auto source = random_mlp<double>({5, 8, 3}, Activation::tanh, Activation::identity, rng);
  const auto start = random_mlp<double>({5, 8, 3}, Activation::tanh, Activation::identity, rng);
  auto target = start;
  polyak_update(target, source, 0.995);
  for (int l = 0; l < 2; ++l) {
    for (Index i = 0; i < start.layer(l).weight.size(); ++i)
      EXPECT_NEAR(target.layer(l).weight.data()[i],
                  0.995 * start.layer(l).weight.data()[i] + 0.005 * source.layer(l).weight.data()[i],
                  1e-15);
    for (Index i = 0; i < start.layer(l).bias.size(); ++i)
      EXPECT_NEAR(target.layer(l).bias[i],
                  0.995 * start.layer(l).bias[i] + 0.005 * source.layer(l).bias[i], 1e-15);
  }
  auto unchanged = start;
  polyak_update(unchanged, source, 1.0);
  EXPECT_EQ(unchanged.layer(1).weight, start.layer(1).weight);
  auto copied = start;
  polyak_update(copied, source, 0.0);
  EXPECT_EQ(copied.layer(0).weight, source.layer(0).weight);
  EXPECT_EQ(copied.layer(1).bias, source.layer(1).bias);
}

TEST(NnMlp, CopyParametersMakesOutputsEqual) {
  std::mt19937 rng(18);
  const auto source = random_mlp<float>({32, 64, 64, 1}, Activation::fast_tanh, Activation::identity, rng);
  auto target = random_mlp<float>({32, 64, 64, 1}, Activation::fast_tanh, Activation::identity, rng);
  copy_parameters(target, source);
  const MlpMatrix<float> x = random_matrix<float>(32, 9, 1.0, rng);
  Mlp<float>::Workspace ws_s(source, 9), ws_t(target, 9);
  const MlpMatrix<float> ys = source.forward(x, ws_s);
  const MlpMatrix<float> yt = target.forward(x, ws_t);
  EXPECT_EQ(ys, yt);
}

TEST(NnMlp, ParameterEnumerationCoversEveryTensorInOrder) {
  std::mt19937 rng(19);
  auto net = random_mlp<float>({146, 64, 64, 4}, Activation::fast_tanh, Activation::fast_tanh, rng);
  Mlp<float>::Gradient grad(net);
  std::vector<Index> sizes, grad_sizes;
  std::vector<ParameterKind> kinds;
  Index total = 0;
  net.for_each_parameter([&](Eigen::Map<Mlp<float>::Vector> values, ParameterKind kind) {
    sizes.push_back(values.size());
    kinds.push_back(kind);
    total += values.size();
    values.setConstant(float(sizes.size()));  // writes go to the network
  });
  grad.for_each_parameter([&](Eigen::Map<Mlp<float>::Vector> values, ParameterKind) {
    grad_sizes.push_back(values.size());
  });
  EXPECT_EQ(total, net.parameter_count());
  EXPECT_EQ(sizes, (std::vector<Index>{146 * 64, 64, 64 * 64, 64, 64 * 4, 4}));
  EXPECT_EQ(grad_sizes, sizes);
  for (std::size_t i = 0; i < kinds.size(); ++i)
    EXPECT_EQ(kinds[i], i % 2 == 0 ? ParameterKind::weight : ParameterKind::bias);
  EXPECT_EQ(net.layer(0).weight(63, 145), 1.0f);
  EXPECT_EQ(net.layer(1).bias(0), 4.0f);
  EXPECT_EQ(net.layer(2).bias(3), 6.0f);
  const auto& const_net = net;
  float sum = 0;
  const_net.for_each_parameter([&](Eigen::Map<const Mlp<float>::Vector> values, ParameterKind) {
    sum += values.sum();
  });
  EXPECT_FLOAT_EQ(sum, 1.0f * 146 * 64 + 2.0f * 64 + 3.0f * 64 * 64 + 4.0f * 64 + 5.0f * 256 + 6.0f * 4);
}

}  // namespace
}  // namespace rotorlab::nn
