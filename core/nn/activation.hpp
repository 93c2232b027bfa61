// Elementwise activations of the dense layers.
//
// fast_tanh is the reference implementation's rational approximation of tanh:
//   fast_tanh(x) = c (27 + c^2) / (27 + 9 c^2),  c = clamp(x, -3, 3).
// It reaches exactly +-1 at c = +-3 and its derivative there is 0 from both sides, so the
// clamped function is C1. Its exact derivative is
//   fast_tanh'(x) = (c^2 - 9)^2 / (9 (3 + c^2)^2),
// which is 0 outside the clamp because c = +-3 there.
//
// Derivative convention: the batched derivative takes both the pre-activation and the
// activation output, and each activation reads the cheaper one: tanh uses the output
// (1 - y^2), fast_tanh the pre-activation (the formula above), identity neither.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <type_traits>
#if defined(__wasm_simd128__)
#include <wasm_simd128.h>
#endif

namespace rotorlab::nn {

enum class Activation { identity, tanh, fast_tanh };

template <typename Scalar>
Scalar fast_tanh(Scalar x) {
  const Scalar c = x < Scalar(-3) ? Scalar(-3) : (x > Scalar(3) ? Scalar(3) : x);
  return c * (Scalar(27) + c * c) / (Scalar(27) + Scalar(9) * c * c);
}

// d fast_tanh / dx at the pre-activation x.
template <typename Scalar>
Scalar fast_tanh_derivative(Scalar x) {
  const Scalar c = x < Scalar(-3) ? Scalar(-3) : (x > Scalar(3) ? Scalar(3) : x);
  const Scalar c2 = c * c;
  const Scalar num = c2 - Scalar(9);
  const Scalar den = Scalar(3) + c2;
  return num * num / (Scalar(9) * den * den);
}

template <typename Scalar>
Scalar activate(Activation f, Scalar x) {
  switch (f) {
    case Activation::tanh: return std::tanh(x);
    case Activation::fast_tanh: return fast_tanh(x);
    case Activation::identity: break;
  }
  return x;
}

// d f / dx at the pre-activation x.
template <typename Scalar>
Scalar activation_derivative(Activation f, Scalar x) {
  switch (f) {
    case Activation::tanh: {
      const Scalar y = std::tanh(x);
      return Scalar(1) - y * y;
    }
    case Activation::fast_tanh: return fast_tanh_derivative(x);
    case Activation::identity: break;
  }
  return Scalar(1);
}

template <typename Scalar>
using ActivationMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

namespace activation_detail {

template <typename Scalar>
using FlatArray = Eigen::Array<Scalar, Eigen::Dynamic, 1>;

// Calls op(flat arrays...) on the same elements of every matrix: once over all of them
// when all are contiguous (the workspace case; Eigen's flat loop is several times faster
// than its strided one), else once per column.
template <typename Scalar, class Op, class... Matrices>
void flat(Op op, Eigen::Index rows, Eigen::Index cols, Matrices&&... m) {
  const bool contiguous = ((m.outerStride() == rows) && ...);
  const Eigen::Index n = contiguous ? rows * cols : rows;
  const auto view = [n](auto& matrix, Eigen::Index column) {
    using Element = std::remove_pointer_t<decltype(matrix.data())>;
    using Map = Eigen::Map<std::conditional_t<std::is_const_v<Element>, const FlatArray<Scalar>,
                                              FlatArray<Scalar>>>;
    return Map(matrix.data() + column * matrix.outerStride(), n);
  };
  for (Eigen::Index j = 0; j < (contiguous ? 1 : cols); ++j) op(view(m, j)...);
}

#if defined(__wasm_simd128__)
// fast_tanh and its derivative in WebAssembly. Eigen 3.4 has no WebAssembly SIMD backend:
// LLVM vectorises its loops, but writes the clamp as f32x4.max/min, whose NaN and
// signed-zero rules V8 lowers to several instructions each, and rebuilds every constant
// in every iteration. pmax/pmin are std::max/min's own rule (a < b ? b : a, as Eigen's
// cwiseMax/cwiseMin), one instruction each; the constants are splatted once, read through
// volatile so that LLVM cannot fold them back into the loop. The same operations in the
// same order as the Eigen expressions below, so the same values.
struct FastTanhLanes {
  v128_t minus_k3, k3, k9, k27;
  FastTanhLanes() {
    volatile float three = 3.0f, nine = 9.0f, twenty_seven = 27.0f;
    k3 = wasm_f32x4_splat(three);
    minus_k3 = wasm_f32x4_neg(k3);  // kept, not negated in the loop: its sign mask is a constant too
    k9 = wasm_f32x4_splat(nine);
    k27 = wasm_f32x4_splat(twenty_seven);
  }
  v128_t clamp(v128_t x) const { return wasm_f32x4_pmin(wasm_f32x4_pmax(x, minus_k3), k3); }
};

inline float clamp3(float x) { return std::min(std::max(x, -3.0f), 3.0f); }

// y = fast_tanh(x) over n floats; y may alias x.
inline void fast_tanh_lanes(const float* x, float* y, Eigen::Index n) {
  const FastTanhLanes k;
  Eigen::Index i = 0;
  for (; i + 4 <= n; i += 4) {
    const v128_t c = k.clamp(wasm_v128_load(x + i)), c2 = wasm_f32x4_mul(c, c);
    wasm_v128_store(y + i, wasm_f32x4_div(wasm_f32x4_mul(c, wasm_f32x4_add(k.k27, c2)),
                                          wasm_f32x4_add(k.k27, wasm_f32x4_mul(k.k9, c2))));
  }
  for (; i < n; ++i) {
    const float c = clamp3(x[i]);
    y[i] = c * (27.0f + c * c) / (27.0f + 9.0f * (c * c));
  }
}

// d *= fast_tanh'(x) over n floats.
inline void fast_tanh_derivative_lanes(const float* x, float* d, Eigen::Index n) {
  const FastTanhLanes k;
  Eigen::Index i = 0;
  for (; i + 4 <= n; i += 4) {
    const v128_t c = k.clamp(wasm_v128_load(x + i)), c2 = wasm_f32x4_mul(c, c);
    const v128_t t = wasm_f32x4_sub(c2, k.k9), u = wasm_f32x4_add(k.k3, c2);
    const v128_t f = wasm_f32x4_div(wasm_f32x4_mul(t, t), wasm_f32x4_mul(k.k9, wasm_f32x4_mul(u, u)));
    wasm_v128_store(d + i, wasm_f32x4_mul(wasm_v128_load(d + i), f));
  }
  for (; i < n; ++i) {
    const float c = clamp3(x[i]), c2 = c * c;
    d[i] *= ((c2 - 9.0f) * (c2 - 9.0f)) / (9.0f * ((3.0f + c2) * (3.0f + c2)));
  }
}
#endif

}  // namespace activation_detail

// out = f(pre), elementwise; out may alias pre.
template <typename Scalar>
void activate(Activation f, const Eigen::Ref<const ActivationMatrix<Scalar>>& pre,
              Eigen::Ref<ActivationMatrix<Scalar>> out) {
  eigen_assert(pre.rows() == out.rows() && pre.cols() == out.cols());
  const auto apply = [&](auto op) {
    activation_detail::flat<Scalar>(op, pre.rows(), pre.cols(), pre, out);
  };
  switch (f) {
    case Activation::identity:
      apply([](auto x, auto y) { y = x; });
      return;
    case Activation::tanh:
      apply([](auto x, auto y) { y = x.tanh(); });
      return;
    case Activation::fast_tanh:
      apply([](auto x, auto y) {
#if defined(__wasm_simd128__)
        if constexpr (std::is_same_v<Scalar, float>) return activation_detail::fast_tanh_lanes(x.data(), y.data(), x.size());
#endif
        const auto c = x.cwiseMax(Scalar(-3)).cwiseMin(Scalar(3));
        y = c * (Scalar(27) + c.square()) / (Scalar(27) + Scalar(9) * c.square());
      });
      return;
  }
}

// delta *= f'(pre), elementwise, with f' read from pre or out as documented at the top.
// This turns dL/d(output) into dL/d(pre-activation) in place.
template <typename Scalar>
void multiply_by_derivative(Activation f, const Eigen::Ref<const ActivationMatrix<Scalar>>& pre,
                            const Eigen::Ref<const ActivationMatrix<Scalar>>& out,
                            Eigen::Ref<ActivationMatrix<Scalar>> delta) {
  const Eigen::Index rows = delta.rows(), cols = delta.cols();
  switch (f) {
    case Activation::identity: return;
    case Activation::tanh:
      eigen_assert(out.rows() == rows && out.cols() == cols);
      activation_detail::flat<Scalar>([](auto y, auto d) { d *= Scalar(1) - y.square(); }, rows,
                                      cols, out, delta);
      return;
    case Activation::fast_tanh:
      eigen_assert(pre.rows() == rows && pre.cols() == cols);
      activation_detail::flat<Scalar>(
          [](auto x, auto d) {
#if defined(__wasm_simd128__)
            if constexpr (std::is_same_v<Scalar, float>) return activation_detail::fast_tanh_derivative_lanes(x.data(), d.data(), x.size());
#endif
            const auto c2 = x.cwiseMax(Scalar(-3)).cwiseMin(Scalar(3)).square();
            d *= (c2 - Scalar(9)).square() / (Scalar(9) * (Scalar(3) + c2).square());
          },
          rows, cols, pre, delta);
      return;
  }
}

}  // namespace rotorlab::nn
