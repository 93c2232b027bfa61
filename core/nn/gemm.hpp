// Matrix products for the small dense layers (64 wide, batch 256), all column-major:
//   gemm_nn: C = A B (+ bias broadcast over columns)   forward, and dX = W^T dZ on a W^T copy
//   gemm_nt: C = A B^T                                 weight gradient dW = dZ X^T
//
// Why not Eigen's product: at these sizes Eigen spends much of its time packing operands
// and reaches about 60% of this machine's FMA peak; it also heap-allocates its packing
// buffers once they exceed EIGEN_STACK_ALLOCATION_LIMIT (the 64x146x256 actor layer does).
// Here A's columns are already the "packed" layout a register-blocked kernel wants, so
// the kernel reads A and B in place: a tile of kTileVectors SIMD vectors of rows by
// kTileCols columns of C stays in registers while k runs over the depth, each step
// loading one column segment of A and broadcasting kTileCols scalars of B. No packing and
// no allocation; natively no blocking either (the operands fit in L1/L2), while 16-byte
// vectors (WebAssembly) walk the depth and C's columns in blocks (kDepthBlock,
// kColumnPanel). Depths of 1 to 4 keep A's block in registers instead (stationary_rows).
//
// Rows come in whole vectors; the few rows left over (the 4-row actor and 1-row critic
// output layers) would leave most lanes of a broadcast empty, so they take other routes:
// for A B each element becomes a dot product along the depth, and A B^T is computed
// transposed (B's columns are long). Eigen's product is not used at all.
//
// The kernels rely on the compiler contracting a * b + c into FMA (GCC does in its
// default GNU mode, clang within an expression); WebAssembly has it only with relaxed
// SIMD (multiply_add).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstring>
#include <limits>
#include <type_traits>

namespace rotorlab::nn {

namespace gemm_detail {

using Eigen::Index;

#if defined(__AVX512F__)
inline constexpr int kSimdBytes = 64;
inline constexpr int kTileVectors = 4;
inline constexpr int kTileCols = 6;  // 4 x 6 accumulators + 4 loads of 32 registers
#elif defined(__AVX__)
inline constexpr int kSimdBytes = 32;
inline constexpr int kTileVectors = 2;  // 2 x 6 accumulators + 2 loads + 1 broadcast of 16:
inline constexpr int kTileCols = 6;     // 8 loads per 12 FMAs, where 4 x 2 was load-bound
#else
inline constexpr int kSimdBytes = 16;
inline constexpr int kTileVectors = 4;
inline constexpr int kTileCols = 2;
#endif

// GCC/Clang vector extension: plain arithmetic operators, lowered to the target's SIMD.
template <typename Scalar, int Bytes>
struct SimdType {
  typedef Scalar type __attribute__((vector_size(Bytes)));
};
template <typename Scalar>
using Wide = typename SimdType<Scalar, kSimdBytes>::type;
template <typename Scalar>
inline constexpr Index kLanes = sizeof(Wide<Scalar>) / sizeof(Scalar);

template <class V, typename Scalar>
inline V load(const Scalar* p) {
  V v;
  std::memcpy(&v, p, sizeof(V));
  return v;
}

template <class V, typename Scalar>
inline void store(Scalar* p, const V& v) {
  std::memcpy(p, &v, sizeof(V));
}

// acc + a * b, b a vector or a scalar for every lane. SIMD128 has no fused multiply-add;
// relaxed SIMD (-mrelaxed-simd) has one, which LLVM 14 calls __builtin_wasm_fma_f32x4(a, b,
// c) = a * b + c and writes as the proposal's early opcode: the build rewrites it to the
// standard f32x4.relaxed_madd (wasm/relaxed_madd.mjs). b - V{} broadcasts a scalar (taking
// +0 away changes no value, so it costs nothing).
template <class V, class B>
inline V multiply_add(const V& acc, const V& a, const B& b) {
#if defined(__wasm_relaxed_simd__)
  if constexpr (std::is_same_v<V, Wide<float>>) return __builtin_wasm_fma_f32x4(a, b - V{}, acc);
#endif
  return acc + a * b;
}

// Where a result block goes: C at row/column offsets.
template <typename Scalar>
struct Output {
  Scalar* c;
  Index ldc;

  Output at(Index row, Index col) const { return {c + row + col * ldc, ldc}; }
  template <class V>
  void put(Index row, Index col, const V& v) const {
    store(c + row + col * ldc, v);
  }
};

// Where B's element (k, j) lives: B is KxN column-major for nn, NxK for nt (B^T used).
template <bool TransposedB>
inline Index b_offset(Index k, Index j, Index ldb) {
  return TransposedB ? j + k * ldb : k + j * ldb;
}

// One register tile: C[0 : MR*lanes, 0 : NR] = start + sum_k A[:, k] B[k, 0 : NR], where
// start is C itself when `accumulate` (a later depth block), else the bias or zero.
template <class V, int MR, int NR, bool TransposedB, typename Scalar>
inline void tile(Index depth, const Scalar* a, Index lda, const Scalar* b, Index ldb,
                 const Scalar* bias, bool accumulate, const Output<Scalar>& out) {
  constexpr int kL = sizeof(V) / sizeof(Scalar);
  V acc[MR][NR];
  for (int r = 0; r < MR; ++r) {
    const V init = bias ? load<V>(bias + r * kL) : V{};
    for (int col = 0; col < NR; ++col) acc[r][col] = accumulate ? load<V>(out.c + r * kL + col * out.ldc) : init;
  }
  // A and B are walked by pointers stepped once per k: LLVM's WebAssembly backend keeps
  // k * lda as a multiply in every iteration, and the integer work then crowds the
  // multiply-adds on narrower cores (AVX2 hosts). The same loads, so the same sums.
  const Index b_step = b_offset<TransposedB>(1, 0, ldb);
  for (Index k = 0; k < depth; ++k, a += lda, b += b_step) {
    V column[MR];
    for (int r = 0; r < MR; ++r) column[r] = load<V>(a + r * kL);
    for (int col = 0; col < NR; ++col) {
      const Scalar s = b[b_offset<TransposedB>(0, col, ldb)];
      for (int r = 0; r < MR; ++r) acc[r][col] = multiply_add(acc[r][col], column[r], s);
    }
  }
  for (int col = 0; col < NR; ++col)
    for (int r = 0; r < MR; ++r) out.put(r * kL, col, acc[r][col]);
}

// The last n < kTileCols columns: pick the tile width at compile time.
template <class V, int MR, int NR, bool TransposedB, typename Scalar>
inline void tail_tile(Index n, Index depth, const Scalar* a, Index lda, const Scalar* b,
                      Index ldb, const Scalar* bias, bool accumulate, const Output<Scalar>& out) {
  if constexpr (NR > 0) {
    if (n == NR)
      tile<V, MR, NR, TransposedB>(depth, a, lda, b, ldb, bias, accumulate, out);
    else
      tail_tile<V, MR, NR - 1, TransposedB>(n, depth, a, lda, b, ldb, bias, accumulate, out);
  }
}

// Depth up to kStationaryDepth (the input gradients of the output layers, W^T dZ with one
// or four outputs): tile() would load A's block again for every kTileCols columns and do
// little else between its loads and stores; here A's block stays in registers while B's
// columns stream past, Depth broadcasts and MR stores each (at depth 1 without a bias:
// outer_product_rows below). The same multiply-adds per element, in the same order, as
// tile(), so the same values.
inline constexpr int kStationaryDepth = 4;
// x86-64's vector registers; V8 keeps one of WebAssembly's 16 for itself, and a group
// also needs one for B's broadcast.
inline constexpr int kVectorRegisters = kSimdBytes == 64 ? 32 : 16;

template <class V, int MR, int Depth, bool TransposedB, typename Scalar>
void stationary_block(Index cols, const Scalar* a, Index lda, const Scalar* b, Index ldb,
                      const Scalar* bias, bool accumulate, const Output<Scalar>& out) {
  constexpr int kL = sizeof(V) / sizeof(Scalar);
  V column[Depth][MR], init[MR];
  for (int r = 0; r < MR; ++r) {
    for (int k = 0; k < Depth; ++k) column[k][r] = load<V>(a + r * kL + k * lda);
    init[r] = bias ? load<V>(bias + r * kL) : V{};
  }
  for (Index j = 0; j < cols; ++j) {
    V acc[MR];
    for (int r = 0; r < MR; ++r) acc[r] = accumulate ? load<V>(out.c + r * kL + j * out.ldc) : init[r];
    for (int k = 0; k < Depth; ++k) {
      const Scalar s = b[b_offset<TransposedB>(k, j, ldb)];
      for (int r = 0; r < MR; ++r) acc[r] = multiply_add(acc[r], column[k][r], s);
    }
    for (int r = 0; r < MR; ++r) out.put(r * kL, j, acc[r]);
  }
}

// C = A B at depth 1 without a bias or a sum to add to (the input gradient of a one-output
// layer): an outer product, each result one multiply, which is what a multiply-add onto zero
// gives (but for the sign of an exact zero) without the zeroed register a destructive FMA
// needs first, or WebAssembly's separate add. MR vectors of A stay in registers while the
// columns stream past, one broadcast and MR stores each, through pointers stepped once a
// column: with one multiply a store, the loop's own index arithmetic and the broadcasts
// are what it spends its time on otherwise.
template <class V, int MR, bool TransposedB, typename Scalar>
void outer_product_block(Index cols, const Scalar* a, const Scalar* b, Index ldb, const Output<Scalar>& out) {
  constexpr int kL = sizeof(V) / sizeof(Scalar);
  V column[MR];
  for (int r = 0; r < MR; ++r) column[r] = load<V>(a + r * kL);
  const Index b_step = b_offset<TransposedB>(0, 1, ldb);
  Scalar* c = out.c;
  for (Index j = 0; j < cols; ++j, b += b_step, c += out.ldc) {
    const Scalar s = *b;
    for (int r = 0; r < MR; ++r) store(c + r * kL, V(column[r] * s));
  }
}

// Vectors of rows per outer-product block: 8 of 128 bits leave V8 registers for the
// broadcast and a product (4, as at the other stationary depths, left the outer product
// at about half the module's peak; docs/results.md, "Browser trainer", session 22).
inline constexpr int kOuterVectors = 8;

// Rows [0, rows) of the outer product in blocks of kOuterVectors, then one narrower block
// (its width picked at compile time); returns the rows covered, a multiple of the vector
// length.
template <bool TransposedB, typename Scalar>
Index outer_product_rows(Index rows, Index cols, const Scalar* a, const Scalar* b, Index ldb,
                         const Output<Scalar>& out) {
  using V = Wide<Scalar>;
  constexpr Index kRows = kOuterVectors * kLanes<Scalar>;
  Index row = 0;
  for (; row + kRows <= rows; row += kRows)
    outer_product_block<V, kOuterVectors, TransposedB>(cols, a + row, b, ldb, out.at(row, 0));
  const Index left = (rows - row) / kLanes<Scalar>;
  const auto remainder = [&](auto self, auto vectors) {
    constexpr int kVectors = decltype(vectors)::value;
    if constexpr (kVectors > 0) {
      if (left == kVectors)
        outer_product_block<V, kVectors, TransposedB>(cols, a + row, b, ldb, out.at(row, 0));
      else
        self(self, std::integral_constant<int, kVectors - 1>{});
    }
  };
  remainder(remainder, std::integral_constant<int, kOuterVectors - 1>{});
  return row + left * kLanes<Scalar>;
}

// MR vectors of rows at depth Depth <= kStationaryDepth (picked at compile time), in
// groups whose A block, accumulators and starting values fit the vector registers.
template <class V, int MR, int Depth, bool TransposedB, typename Scalar>
void stationary_rows(Index cols, Index depth, const Scalar* a, Index lda, const Scalar* b,
                     Index ldb, const Scalar* bias, bool accumulate, const Output<Scalar>& out) {
  if constexpr (Depth > 1) {
    if (depth < Depth)
      return stationary_rows<V, MR, Depth - 1, TransposedB>(cols, depth, a, lda, b, ldb, bias,
                                                            accumulate, out);
  }
  constexpr int kL = sizeof(V) / sizeof(Scalar);
  constexpr int kGroup = std::max(1, std::min(MR, (kVectorRegisters - 2) / (Depth + 2)));
  for (int r = 0; r + kGroup <= MR; r += kGroup)
    stationary_block<V, kGroup, Depth, TransposedB>(cols, a + r * kL, lda, b, ldb,
                                                    bias ? bias + r * kL : nullptr, accumulate,
                                                    out.at(r * kL, 0));
  if constexpr (MR % kGroup != 0) {
    constexpr int kDone = MR - MR % kGroup;
    stationary_block<V, MR % kGroup, Depth, TransposedB>(
        cols, a + kDone * kL, lda, b, ldb, bias ? bias + kDone * kL : nullptr, accumulate,
        out.at(kDone * kL, 0));
  }
}

// With 128-bit vectors (WebAssembly) the depth is walked in blocks of 64: a register
// tile is then 16 rows by 2 columns, so each of many tiles reads all of B's depth, and at
// the weight gradients' depth (the batch, 256 columns of 64 values each of A and B) that
// is more than L1 holds; in blocks, B's block stays in L1 while every tile takes it, C
// summing across blocks in the same order as without them. At 64, B's block (64 of its
// columns by 64, 16 KB) stays in a 32 KB L1 (Zen 3) beside the tile's A; at 128 it filled
// it (docs/results.md, "Browser trainer"; 128 had been chosen on Zen 5, whose 48 KB L1
// holds either). AVX-512's 64 x 6 tiles take B in few passes and trained slower in
// blocks; AVX2's stay as they were measured, unblocked.
inline constexpr Index kDepthBlock = kSimdBytes == 16 ? 64 : std::numeric_limits<Index>::max();
// For the same reason C's columns are walked in panels of 64 there: a forward product at
// batch 256 reads B (64 x 256, 64 KB) once per 16-row block, from L2; a panel's B (16 KB)
// stays in L1 while every row block takes it. Each tile as without panels, so the same sums.
inline constexpr Index kColumnPanel = kSimdBytes == 16 ? 64 : std::numeric_limits<Index>::max();

// All columns of C for one block of MR vectors of rows.
template <class V, int MR, bool TransposedB, typename Scalar>
void row_block(Index cols, Index depth, const Scalar* a, Index lda, const Scalar* b, Index ldb,
               const Scalar* bias, bool accumulate, const Output<Scalar>& out) {
  if (depth >= 1 && depth <= kStationaryDepth)
    return stationary_rows<V, MR, kStationaryDepth, TransposedB>(cols, depth, a, lda, b, ldb, bias,
                                                                 accumulate, out);
  Index j = 0;
  for (; j + kTileCols <= cols; j += kTileCols)
    tile<V, MR, kTileCols, TransposedB>(depth, a, lda, b + b_offset<TransposedB>(0, j, ldb), ldb,
                                        bias, accumulate, out.at(0, j));
  tail_tile<V, MR, kTileCols - 1, TransposedB>(
      cols - j, depth, a, lda, b + b_offset<TransposedB>(0, j, ldb), ldb, bias, accumulate, out.at(0, j));
}

// Rows [0, rows) in blocks of up to kTileVectors wide vectors; returns the number of rows
// covered (a multiple of the vector length).
template <bool TransposedB, typename Scalar>
Index vector_rows(Index rows, Index cols, Index depth, const Scalar* a, Index lda,
                  const Scalar* b, Index ldb, const Scalar* bias, const Output<Scalar>& out) {
  using V = Wide<Scalar>;
  if (depth == 1 && !bias) return outer_product_rows<TransposedB>(rows, cols, a, b, ldb, out);
  Index row = 0;
  // At the stationary depths B (at most 4 values a column) is in L1 whatever its width,
  // and panels would only restart the column loop of every row block.
  const Index panel_width = depth <= kStationaryDepth ? std::max<Index>(cols, 1) : kColumnPanel;
  for (Index j0 = 0; j0 == 0 || j0 < cols; j0 += panel_width) {
    const Index panel = std::min(panel_width, cols - j0);
    row = 0;
    const auto block = [&](auto vectors) {
      constexpr int kVectors = decltype(vectors)::value;
      for (Index k0 = 0; k0 == 0 || k0 < depth; k0 += kDepthBlock)
        row_block<V, kVectors, TransposedB>(panel, std::min(kDepthBlock, depth - k0), a + row + k0 * lda, lda,
                                            b + b_offset<TransposedB>(k0, j0, ldb), ldb,
                                            bias ? bias + row : nullptr, k0 > 0, out.at(row, j0));
      row += kVectors * kLanes<Scalar>;
    };
    while (row + kTileVectors * kLanes<Scalar> <= rows)
      block(std::integral_constant<int, kTileVectors>{});
    // The fewer than kTileVectors whole vectors left: one narrower block, its width chosen
    // at compile time from kTileVectors - 1 down.
    const Index left = (rows - row) / kLanes<Scalar>;
    const auto remainder = [&](auto self, auto vectors) {
      constexpr int kVectors = decltype(vectors)::value;
      if constexpr (kVectors > 0) {
        if (left == kVectors)
          block(vectors);
        else
          self(self, std::integral_constant<int, kVectors - 1>{});
      }
    };
    remainder(remainder, std::integral_constant<int, kTileVectors - 1>{});
  }
  return row;
}

// Sum of a vector's lanes, halving the width each step.
template <typename Scalar, int Bytes>
inline Scalar horizontal_sum(const typename SimdType<Scalar, Bytes>::type& v) {
  if constexpr (Bytes > 16) {
    typename SimdType<Scalar, Bytes / 2>::type low, high;
    std::memcpy(&low, &v, Bytes / 2);
    std::memcpy(&high, reinterpret_cast<const char*>(&v) + Bytes / 2, Bytes / 2);
    return horizontal_sum<Scalar, Bytes / 2>(low + high);
  } else {
    Scalar sum = 0;
    for (int i = 0; i < Bytes / int(sizeof(Scalar)); ++i) sum += v[i];
    return sum;
  }
}

// Stack scratch for the few-row paths below: they work on chunks of this many depth
// (nn) or column (nt) entries.
inline constexpr Index kChunk = 256;

// C[0 : MR, 0 : NC] = (first ? bias : C) + A B over one depth chunk, each element a dot
// product of a row of A (transposed into at) and a column of B, vectorised along the
// depth.
template <int MR, int NC, typename Scalar>
inline void dot_tile(Index depth, const Scalar (&at)[MR][kChunk], const Scalar* b, Index ldb,
                     const Scalar* bias, bool first, const Output<Scalar>& out) {
  using V = Wide<Scalar>;
  V acc[MR][NC] = {};
  Index k = 0;
  for (; k + kLanes<Scalar> <= depth; k += kLanes<Scalar>) {
    V row[MR];
    for (int r = 0; r < MR; ++r) row[r] = load<V>(&at[r][k]);
    for (int col = 0; col < NC; ++col) {
      const V column = load<V>(b + col * ldb + k);
      for (int r = 0; r < MR; ++r) acc[r][col] = multiply_add(acc[r][col], row[r], column);
    }
  }
  for (int col = 0; col < NC; ++col)
    for (int r = 0; r < MR; ++r) {
      Scalar sum = horizontal_sum<Scalar, sizeof(V)>(acc[r][col]);
      for (Index kk = k; kk < depth; ++kk) sum += at[r][kk] * b[col * ldb + kk];
      Scalar& result = out.c[r + col * out.ldc];
      result = (first ? (bias ? bias[r] : Scalar(0)) : result) + sum;
    }
}

template <int MR, int NC, typename Scalar>
inline void dot_tail(Index n, Index depth, const Scalar (&at)[MR][kChunk], const Scalar* b,
                     Index ldb, const Scalar* bias, bool first, const Output<Scalar>& out) {
  if constexpr (NC > 0) {
    if (n == NC)
      dot_tile<MR, NC>(depth, at, b, ldb, bias, first, out);
    else
      dot_tail<MR, NC - 1>(n, depth, at, b, ldb, bias, first, out);
  }
}

// C = A B (+ bias) for MR rows, fewer than one vector: e.g. the 4-row actor and 1-row
// critic output layers, where broadcasting B would leave most vector lanes empty.
template <int MR, typename Scalar>
void dot_rows(Index cols, Index depth, const Scalar* a, Index lda, const Scalar* b, Index ldb,
              const Scalar* bias, const Output<Scalar>& out) {
  constexpr int kCols = 4;
  Scalar at[MR][kChunk];
  for (Index k0 = 0; k0 == 0 || k0 < depth; k0 += kChunk) {
    const Index kc = std::min(kChunk, depth - k0);
    const bool first = k0 == 0;
    for (Index k = 0; k < kc; ++k)
      for (int r = 0; r < MR; ++r) at[r][k] = a[r + (k0 + k) * lda];
    Index j = 0;
    for (; j + kCols <= cols; j += kCols)
      dot_tile<MR, kCols>(kc, at, b + j * ldb + k0, ldb, bias, first, out.at(0, j));
    dot_tail<MR, kCols - 1>(cols - j, kc, at, b + j * ldb + k0, ldb, bias, first, out.at(0, j));
  }
}

template <typename Scalar>
void few_rows_nn(Index rows, Index cols, Index depth, const Scalar* a, Index lda,
                 const Scalar* b, Index ldb, const Scalar* bias, const Output<Scalar>& out) {
  for (Index row = 0; row < rows; row += 4) {
    const Scalar* row_bias = bias ? bias + row : nullptr;
    const Output<Scalar> row_out = out.at(row, 0);
    switch (std::min<Index>(4, rows - row)) {
      case 4: dot_rows<4>(cols, depth, a + row, lda, b, ldb, row_bias, row_out); break;
      case 3: dot_rows<3>(cols, depth, a + row, lda, b, ldb, row_bias, row_out); break;
      case 2: dot_rows<2>(cols, depth, a + row, lda, b, ldb, row_bias, row_out); break;
      default: dot_rows<1>(cols, depth, a + row, lda, b, ldb, row_bias, row_out); break;
    }
  }
}

// C = A B^T for fewer rows than one vector (the output layers' weight gradients):
// computed transposed, C^T = B A^T, whose rows are B's long columns, through a scratch
// of kChunk columns at a time; the last few columns of each chunk are plain dot products.
template <typename Scalar>
void few_rows_nt(Index rows, Index cols, Index depth, const Scalar* a, Index lda,
                 const Scalar* b, Index ldb, Scalar* c, Index ldc) {
  Scalar ct[kChunk * (kLanes<Scalar> - 1)];  // chunk columns x rows, column-major
  for (Index j0 = 0; j0 < cols; j0 += kChunk) {
    const Index n = std::min(kChunk, cols - j0);
    const Output<Scalar> scratch{ct, n};
    const Index done =
        vector_rows<true, Scalar>(n, rows, depth, b + j0, ldb, a, lda, nullptr, scratch);
    for (Index j = done; j < n; ++j)
      for (Index i = 0; i < rows; ++i) {
        Scalar sum = 0;
        for (Index k = 0; k < depth; ++k) sum += a[i + k * lda] * b[j0 + j + k * ldb];
        ct[j + i * n] = sum;
      }
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < rows; ++i) c[i + (j0 + j) * ldc] = ct[j + i * n];
  }
}

template <typename Scalar>
void nn(Index rows, Index cols, Index depth, const Scalar* a, Index lda, const Scalar* b,
        Index ldb, const Scalar* bias, const Output<Scalar>& out) {
  const Index done = vector_rows<false, Scalar>(rows, cols, depth, a, lda, b, ldb, bias, out);
  if (done < rows)
    few_rows_nn(rows - done, cols, depth, a + done, lda, b, ldb, bias ? bias + done : nullptr,
                out.at(done, 0));
}

}  // namespace gemm_detail

template <typename Scalar>
using GemmMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

// C = A B, plus bias[i] added to every element of row i when bias is not null.
// A: M x K, B: K x N, C: M x N; C must not overlap A or B.
template <typename Scalar>
void gemm_nn(Eigen::Ref<GemmMatrix<Scalar>> c, const Eigen::Ref<const GemmMatrix<Scalar>>& a,
             const Eigen::Ref<const GemmMatrix<Scalar>>& b, const Scalar* bias = nullptr) {
  eigen_assert(a.rows() == c.rows() && b.rows() == a.cols() && b.cols() == c.cols());
  gemm_detail::nn(c.rows(), c.cols(), a.cols(), a.data(), a.outerStride(), b.data(),
                  b.outerStride(), bias, gemm_detail::Output<Scalar>{c.data(), c.outerStride()});
}

// C = A B^T (+ bias as gemm_nn's). A: M x K, B: N x K, C: M x N; C must not overlap A or
// B. Rows in whole vectors sum in gemm_nn's order, so A B^T equals gemm_nn's A B for B^T
// stored as B: a forward pass can read a batch stored feature-major as it lies.
template <typename Scalar>
void gemm_nt(Eigen::Ref<GemmMatrix<Scalar>> c, const Eigen::Ref<const GemmMatrix<Scalar>>& a,
             const Eigen::Ref<const GemmMatrix<Scalar>>& b, const Scalar* bias = nullptr) {
  using namespace gemm_detail;
  eigen_assert(a.rows() == c.rows() && b.cols() == a.cols() && b.rows() == c.cols());
  const Output<Scalar> out{c.data(), c.outerStride()};
  const Index done = vector_rows<true, Scalar>(c.rows(), c.cols(), a.cols(), a.data(),
                                               a.outerStride(), b.data(), b.outerStride(),
                                               bias, out);
  if (done < c.rows()) {
    few_rows_nt(c.rows() - done, c.cols(), a.cols(), a.data() + done, a.outerStride(), b.data(),
                b.outerStride(), c.data() + done, c.outerStride());
    if (bias) c.bottomRows(c.rows() - done).colwise() += Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(bias + done, c.rows() - done);
  }
}

}  // namespace rotorlab::nn
