// The hand-written products against Eigen's, over shapes that reach every code path:
// full register tiles, row remainders of wide vectors, 16-byte vectors and Eigen's
// fallback, column remainders, strided operands, and both scalar types.
#include "core/nn/gemm.hpp"

#include <gtest/gtest.h>

#include <random>

namespace rotorlab::nn {
namespace {

template <typename Scalar>
GemmMatrix<Scalar> random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  GemmMatrix<Scalar> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = Scalar(u(rng));
  return m;
}

template <typename Scalar>
double relative_error(const GemmMatrix<Scalar>& got, const GemmMatrix<Scalar>& want) {
  return (got - want).norm() / std::max<double>(want.norm(), 1e-30);
}

// 6, 12 and 28 leave three vectors of rows over (16-byte vectors of doubles, of floats, of
// floats after a full block): at small depths the stationary path splits them in groups.
constexpr int kRows[] = {1, 3, 4, 5, 6, 8, 12, 16, 20, 28, 33, 48, 64, 68, 100, 146};
constexpr int kCols[] = {1, 2, 5, 6, 7, 13, 256};
// 1-4 take the A-stationary path (gemm.hpp kStationaryDepth), 5 and up the register tiles;
// with 16-byte vectors (the rotorlab_gemm_sse2_tests build, WebAssembly's layout) 66 and
// 146 end in a depth block of 2 and 18.
constexpr int kDepths[] = {1, 2, 3, 4, 5, 64, 66, 146};

template <typename Scalar>
void check_nn(double tolerance) {
  std::mt19937 rng(1);
  for (int m : kRows)
    for (int n : kCols)
      for (int k : kDepths) {
        const auto a = random_matrix<Scalar>(m, k, rng);
        const auto b = random_matrix<Scalar>(k, n, rng);
        const auto bias = random_matrix<Scalar>(m, 1, rng);
        GemmMatrix<Scalar> c(m, n), with_bias(m, n);
        gemm_nn<Scalar>(c, a, b);
        gemm_nn<Scalar>(with_bias, a, b, bias.data());
        const GemmMatrix<Scalar> want = a * b;
        const GemmMatrix<Scalar> want_bias = want + bias.replicate(1, n);
        EXPECT_LT(relative_error(c, want), tolerance) << m << "x" << k << "x" << n;
        EXPECT_LT(relative_error(with_bias, want_bias), tolerance) << m << "x" << k << "x" << n;
      }
}

template <typename Scalar>
void check_nt(double tolerance) {
  std::mt19937 rng(2);
  for (int m : kRows)
    for (int n : kCols)
      for (int k : kDepths) {
        const auto a = random_matrix<Scalar>(m, k, rng);
        const auto b = random_matrix<Scalar>(n, k, rng);
        const auto bias = random_matrix<Scalar>(m, 1, rng);
        GemmMatrix<Scalar> c(m, n), with_bias(m, n);
        gemm_nt<Scalar>(c, a, b);
        gemm_nt<Scalar>(with_bias, a, b, bias.data());
        const GemmMatrix<Scalar> want = a * b.transpose();
        EXPECT_LT(relative_error(c, want), tolerance) << m << "x" << k << "x" << n;
        EXPECT_LT(relative_error(with_bias, GemmMatrix<Scalar>(want + bias.replicate(1, n))), tolerance)
            << m << "x" << k << "x" << n;
      }
}

TEST(NnGemm, NnMatchesEigenFloat) { check_nn<float>(5e-6); }
TEST(NnGemm, NnMatchesEigenDouble) { check_nn<double>(1e-14); }
TEST(NnGemm, NtMatchesEigenFloat) { check_nt<float>(5e-6); }
TEST(NnGemm, NtMatchesEigenDouble) { check_nt<double>(1e-14); }

// A forward pass reads a feature-major batch as B^T: for rows in whole vectors, A B^T
// sums in the same order as A B with B^T stored column-major, to the last bit.
TEST(NnGemm, NtOfTheTransposeEqualsNnBitForBit) {
  std::mt19937 rng(4);
  for (int m : {16, 48, 64, 128})
    for (int n : {1, 7, 128, 256})
      for (int k : {4, 64, 146}) {
        const auto a = random_matrix<float>(m, k, rng);
        const auto b = random_matrix<float>(k, n, rng);
        const auto bias = random_matrix<float>(m, 1, rng);
        const GemmMatrix<float> bt = b.transpose();
        GemmMatrix<float> nn(m, n), nt(m, n);
        gemm_nn<float>(nn, a, b, bias.data());
        gemm_nt<float>(nt, a, bt, bias.data());
        EXPECT_EQ((nn - nt).cwiseAbs().maxCoeff(), 0.0f) << m << "x" << k << "x" << n;
      }
}

// Few-row paths work through stack chunks of the depth (nn) or columns (nt).
TEST(NnGemm, FewRowsSpanSeveralChunks) {
  std::mt19937 rng(4);
  for (int m : {1, 3, 4, 7}) {
    const auto a = random_matrix<float>(m, 600, rng);
    const auto b = random_matrix<float>(600, 9, rng);
    const auto bias = random_matrix<float>(m, 1, rng);
    GemmMatrix<float> c(m, 9);
    gemm_nn<float>(c, a, b, bias.data());
    const GemmMatrix<float> want = a * b + bias.replicate(1, 9);
    EXPECT_LT(relative_error(c, want), 5e-6) << m;

    const auto at = random_matrix<float>(m, 5, rng);
    const auto bt = random_matrix<float>(601, 5, rng);
    GemmMatrix<float> ct(m, 601);
    gemm_nt<float>(ct, at, bt);
    const GemmMatrix<float> want_t = at * bt.transpose();
    EXPECT_LT(relative_error(ct, want_t), 5e-6) << m;
  }
}

TEST(NnGemm, StridedBlocksReadAndWriteOnlyTheirElements) {
  std::mt19937 rng(3);
  const auto big_a = random_matrix<float>(80, 90, rng);
  const auto big_b = random_matrix<float>(70, 60, rng);
  GemmMatrix<float> big_c = GemmMatrix<float>::Constant(100, 40, 7.0f);
  const GemmMatrix<float> before = big_c;
  auto a = big_a.block(3, 5, 68, 33);  // 68 rows: wide, narrow and Eigen row paths
  auto b = big_b.block(2, 1, 33, 17);
  gemm_nn<float>(big_c.block(10, 4, 68, 17), a, b);
  const GemmMatrix<float> want = a * b;
  EXPECT_LT(relative_error<float>(big_c.block(10, 4, 68, 17), want), 5e-6);
  GemmMatrix<float> outside = big_c - before;
  outside.block(10, 4, 68, 17).setZero();
  EXPECT_EQ(outside.cwiseAbs().maxCoeff(), 0.0f);

  auto bt = big_b.block(4, 2, 17, 33);
  gemm_nt<float>(big_c.block(10, 4, 68, 17), a, bt);
  const GemmMatrix<float> want_t = a * bt.transpose();
  EXPECT_LT(relative_error<float>(big_c.block(10, 4, 68, 17), want_t), 5e-6);
}

}  // namespace
}  // namespace rotorlab::nn
