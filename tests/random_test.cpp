// The seeded generator: reproducible, and its distributions have the right moments.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/util/random.hpp"

using namespace rotorlab;

TEST(Random, SameSeedSameNumbers) {
  Rng a(42), b(42), c(43), d(42, 1);
  bool differs_by_seed = false, differs_by_stream = false;
  for (int i = 0; i < 1000; ++i) {
    const float x = a.uniform(), y = b.uniform();
    ASSERT_EQ(x, y);
    differs_by_seed |= x != c.uniform();
    differs_by_stream |= x != d.uniform();
    ASSERT_EQ(a.normal(), b.normal());
  }
  EXPECT_TRUE(differs_by_seed);
  EXPECT_TRUE(differs_by_stream);
  EXPECT_TRUE(a == b);
}

TEST(Random, UniformMoments) {
  Rng rng(1);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  float lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const float x = rng.uniform();
    sum += x;
    sum2 += x * x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - 0.25, 1.0 / 12, 0.002);
  EXPECT_GE(lo, 0.0f);
  EXPECT_LT(hi, 1.0f);
}

TEST(Random, NormalMomentsAndTails) {
  Rng rng(7);
  const int n = 400000;
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  int beyond2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    ASSERT_TRUE(std::isfinite(x));
    m1 += x;
    m2 += x * x;
    m3 += x * x * x;
    m4 += x * x * x * x;
    beyond2 += std::abs(x) > 2;
  }
  EXPECT_NEAR(m1 / n, 0, 0.01);
  EXPECT_NEAR(m2 / n, 1, 0.01);
  EXPECT_NEAR(m3 / n, 0, 0.03);
  EXPECT_NEAR(m4 / n, 3, 0.06);                      // kurtosis of a Gaussian
  EXPECT_NEAR(static_cast<double>(beyond2) / n, 0.0455, 0.002);
}

TEST(Random, FillNormalContinuesTheSameSequence) {
  Rng a(3), b(3);
  std::vector<float> block(1000);
  a.fill_normal(block.data(), 1000);
  for (float x : block) ASSERT_EQ(x, b.normal());
}
