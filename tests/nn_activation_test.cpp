#include "core/nn/activation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/nn_test_support.hpp"

namespace rotorlab::nn {
namespace {

using test::kAllActivations;

TEST(NnActivation, FastTanhHandValues) {
  // c (27 + c^2) / (27 + 9 c^2) worked out by hand.
  EXPECT_DOUBLE_EQ(fast_tanh(0.0), 0.0);
  EXPECT_DOUBLE_EQ(fast_tanh(1.0), 28.0 / 36.0);
  EXPECT_DOUBLE_EQ(fast_tanh(-1.0), -28.0 / 36.0);
  EXPECT_DOUBLE_EQ(fast_tanh(0.5), 0.5 * 27.25 / 29.25);
  EXPECT_DOUBLE_EQ(fast_tanh(2.0), 62.0 / 63.0);
  EXPECT_DOUBLE_EQ(fast_tanh(3.0), 1.0);
  // Clamped to [-3, 3] first.
  EXPECT_DOUBLE_EQ(fast_tanh(4.0), 1.0);
  EXPECT_DOUBLE_EQ(fast_tanh(-100.0), -1.0);
  EXPECT_FLOAT_EQ(fast_tanh(2.0f), 62.0f / 63.0f);
}

TEST(NnActivation, FastTanhDerivativeHandValues) {
  // (c^2 - 9)^2 / (9 (3 + c^2)^2)
  EXPECT_DOUBLE_EQ(fast_tanh_derivative(0.0), 1.0);
  EXPECT_DOUBLE_EQ(fast_tanh_derivative(1.0), 64.0 / 144.0);
  EXPECT_DOUBLE_EQ(fast_tanh_derivative(-1.0), 64.0 / 144.0);
  EXPECT_DOUBLE_EQ(fast_tanh_derivative(2.0), 25.0 / 441.0);
  EXPECT_DOUBLE_EQ(fast_tanh_derivative(3.0), 0.0);
  EXPECT_DOUBLE_EQ(fast_tanh_derivative(-3.0), 0.0);
  EXPECT_DOUBLE_EQ(fast_tanh_derivative(4.0), 0.0);
  EXPECT_DOUBLE_EQ(fast_tanh_derivative(-7.5), 0.0);
}

TEST(NnActivation, FastTanhStaysCloseToTanh) {
  double worst = 0;
  for (double x = -6; x <= 6; x += 1e-3) worst = std::max(worst, std::abs(fast_tanh(x) - std::tanh(x)));
  EXPECT_LT(worst, 0.03);
  EXPECT_GT(worst, 1e-4);  // it is an approximation, not tanh in disguise
}

TEST(NnActivation, DerivativesMatchCentralDifferences) {
  const double h = 1e-6;
  for (Activation f : kAllActivations) {
    for (double x = -5; x <= 5; x += 0.0625) {
      const double numeric = (activate(f, x + h) - activate(f, x - h)) / (2 * h);
      EXPECT_NEAR(activation_derivative(f, x), numeric, 1e-8) << "activation " << int(f) << " x " << x;
    }
  }
}

TEST(NnActivation, BatchedApplyAndDerivativeMatchScalar) {
  using Matrix = ActivationMatrix<float>;
  Matrix pre(7, 9), delta(7, 9);
  for (Eigen::Index i = 0; i < pre.size(); ++i) {
    pre.data()[i] = -4.5f + 0.1423f * float(i);  // covers both clamp regions
    delta.data()[i] = 0.5f + 0.01f * float(i);
  }
  for (Activation f : kAllActivations) {
    Matrix out(7, 9);
    activate<float>(f, pre, out);
    Matrix scaled = delta;
    multiply_by_derivative<float>(f, pre, out, scaled);
    for (Eigen::Index i = 0; i < pre.size(); ++i) {
      const float x = pre.data()[i];
      EXPECT_NEAR(out.data()[i], activate(f, x), 2e-6f) << int(f) << " x " << x;
      EXPECT_NEAR(scaled.data()[i], delta.data()[i] * activation_derivative(f, x), 2e-6f)
          << int(f) << " x " << x;
    }
  }
}

TEST(NnActivation, BatchedApplyMayRunInPlace) {
  ActivationMatrix<double> m(3, 4);
  m << -4, -1, 0, 1, 2, 3, 0.5, -0.5, 5, -2, 0.25, 1.5;
  const ActivationMatrix<double> pre = m;
  activate<double>(Activation::fast_tanh, m, m);
  for (Eigen::Index i = 0; i < m.size(); ++i) EXPECT_DOUBLE_EQ(m.data()[i], fast_tanh(pre.data()[i]));
}

}  // namespace
}  // namespace rotorlab::nn
