#include "core/nn/dense_layer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/nn_test_support.hpp"

namespace rotorlab::nn {
namespace {

using Eigen::Index;
using test::kAllActivations;

template <typename Scalar>
using LayerMatrix = typename DenseLayer<Scalar>::Matrix;

using test::random_matrix;

// sum(r .* f(W x + b)): a scalar loss whose d/d(out) is r.
template <typename Scalar>
Scalar loss(const DenseLayer<Scalar>& layer, const LayerMatrix<Scalar>& x, const LayerMatrix<Scalar>& r) {
  LayerMatrix<Scalar> pre(layer.output_size(), x.cols()), out(layer.output_size(), x.cols());
  layer.forward(x, pre, out);
  return (out.array() * r.array()).sum();
}

TEST(NnDenseLayer, ForwardIsActivationOfAffineMap) {
  std::mt19937 rng(4);
  for (Activation f : kAllActivations) {
    DenseLayer<float> layer(37, 64, f);
    layer.weight = random_matrix<float>(64, 37, 0.5, rng);
    layer.bias = random_matrix<float>(64, 1, 0.5, rng);
    const LayerMatrix<float> x = random_matrix<float>(37, 11, 3.0, rng);
    LayerMatrix<float> pre(64, 11), out(64, 11);
    layer.forward(x, pre, out);
    for (Index j = 0; j < 11; ++j)
      for (Index i = 0; i < 64; ++i) {
        double z = layer.bias[i];
        for (Index k = 0; k < 37; ++k) z += double(layer.weight(i, k)) * double(x(k, j));
        EXPECT_NEAR(out(i, j), activate(f, z), 1e-5) << int(f);
      }
  }
}

// dL/dW, dL/db and dL/dx of every activation against central differences, in double.
// 21 outputs exercise every row path of the products; inputs reach the fast_tanh clamp.
TEST(NnDenseLayer, GradientsMatchCentralDifferences) {
  using M = LayerMatrix<double>;
  std::mt19937 rng(5);
  const Index in = 9, out = 21, batch = 4;
  const double h = 1e-6, tolerance = 1e-7;
  for (Activation f : kAllActivations) {
    DenseLayer<double> layer(in, out, f);
    layer.weight = random_matrix<double>(out, in, 0.6, rng);
    layer.bias = random_matrix<double>(out, 1, 0.6, rng);
    const M x = random_matrix<double>(in, batch, 2.0, rng);
    const M r = random_matrix<double>(out, batch, 1.0, rng);

    M pre(out, batch), y(out, batch), delta = r;
    layer.forward(x, pre, y);
    multiply_by_derivative<double>(f, pre, y, delta);
    M d_weight(out, in), weight_t(in, out), d_x(in, batch);
    typename DenseLayer<double>::Vector d_bias(out);
    layer.parameter_gradient(x, delta, d_weight, d_bias);
    layer.input_gradient(delta, weight_t, d_x);

    const auto central = [&](double& value, auto evaluate) {
      const double saved = value;
      value = saved + h;
      const double plus = evaluate();
      value = saved - h;
      const double minus = evaluate();
      value = saved;
      return (plus - minus) / (2 * h);
    };
    M x_probe = x;
    for (Index i = 0; i < layer.weight.size(); ++i)
      EXPECT_NEAR(d_weight.data()[i],
                  central(layer.weight.data()[i], [&] { return loss(layer, x, r); }), tolerance)
          << int(f) << " weight " << i;
    for (Index i = 0; i < out; ++i)
      EXPECT_NEAR(d_bias[i], central(layer.bias[i], [&] { return loss(layer, x, r); }), tolerance)
          << int(f) << " bias " << i;
    for (Index i = 0; i < x.size(); ++i)
      EXPECT_NEAR(d_x.data()[i], central(x_probe.data()[i], [&] { return loss(layer, x_probe, r); }),
                  tolerance)
          << int(f) << " input " << i;
  }
}

TEST(NnDenseLayer, InputGradientOfSomeRowsEqualsThoseRowsOfTheFullOne) {
  std::mt19937 rng(6);
  DenseLayer<float> layer(32, 64, Activation::tanh);
  layer.weight = random_matrix<float>(64, 32, 0.5, rng);
  const LayerMatrix<float> delta = random_matrix<float>(64, 256, 1.0, rng);
  LayerMatrix<float> weight_t(32, 64), full(32, 256), rows(4, 256);
  layer.input_gradient(delta, weight_t, full);
  layer.input_gradient(delta, weight_t, rows, 28);
  EXPECT_LT((rows - full.middleRows(28, 4)).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(NnDenseLayer, InitIsUniformWithinOneOverSqrtFanIn) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> dist(0.0f, 1.0f);
  auto u = [&] { return dist(rng); };
  DenseLayer<float> layer(146, 64, Activation::fast_tanh);
  layer.init(u);
  const double bound = 1.0 / std::sqrt(146.0);
  const auto w = layer.weight.array().cast<double>();
  const double n = double(w.size());
  EXPECT_LE(w.abs().maxCoeff(), bound);
  EXPECT_GT(w.maxCoeff(), 0.99 * bound);  // the whole range is used
  EXPECT_LT(w.minCoeff(), -0.99 * bound);
  const double mean = w.mean();
  const double variance = (w - mean).square().sum() / n;
  EXPECT_LT(std::abs(mean), 4 * bound / std::sqrt(3 * n));  // 4 standard errors
  EXPECT_NEAR(variance, bound * bound / 3, 0.05 * bound * bound / 3);
  EXPECT_LE(layer.bias.cwiseAbs().maxCoeff(), bound);
  EXPECT_GT(layer.bias.cwiseAbs().maxCoeff(), 0.5 * bound);
}

TEST(NnDenseLayer, InitDrawsWeightsInStorageOrderThenBiases) {
  int calls = 0;
  auto u = [&] { return float(calls++ % 100) / 100.0f; };
  DenseLayer<double> layer(4, 3, Activation::identity);
  layer.init(u);
  EXPECT_EQ(calls, 4 * 3 + 3);
  const double bound = 0.5;  // 1 / sqrt(4)
  for (Index i = 0; i < 12; ++i)
    EXPECT_NEAR(layer.weight.data()[i], (2 * double(float(i) / 100.0f) - 1) * bound, 1e-12);
  for (Index i = 0; i < 3; ++i)
    EXPECT_NEAR(layer.bias[i], (2 * double(float(12 + i) / 100.0f) - 1) * bound, 1e-12);
}

}  // namespace
}  // namespace rotorlab::nn
