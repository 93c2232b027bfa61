// A fully connected layer y = f(W x + b) on batches stored features x batch, column-major
// (one sample per column), and its gradient pieces. Mlp chains these; the layer itself
// owns no buffers, so the caller decides where activations and deltas live.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <type_traits>

#include "core/nn/activation.hpp"
#include "core/nn/gemm.hpp"

namespace rotorlab::nn {

// Weight decay applies to weights only, so enumerations say which one a tensor is.
enum class ParameterKind { weight, bias };

template <typename Scalar = float>
struct DenseLayer {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Index = Eigen::Index;

  Matrix weight;  // outputs x inputs
  Vector bias;    // outputs
  Activation activation = Activation::identity;

  DenseLayer() = default;
  DenseLayer(Index inputs, Index outputs, Activation f)
      : weight(Matrix::Zero(outputs, inputs)), bias(Vector::Zero(outputs)), activation(f) {}

  Index input_size() const { return weight.cols(); }
  Index output_size() const { return weight.rows(); }

  // Weights, then biases, each ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in)); u() is uniform in
  // [0, 1). Weights are drawn in storage (column-major) order.
  template <class Uniform01>
  void init(Uniform01& u) {
    const Scalar bound = Scalar(1) / std::sqrt(Scalar(input_size()));
    const auto draw = [&] { return (Scalar(2) * Scalar(u()) - Scalar(1)) * bound; };
    for (Index i = 0; i < weight.size(); ++i) weight.data()[i] = draw();
    for (Index i = 0; i < bias.size(); ++i) bias[i] = draw();
  }

  // pre = W input + b and out = f(pre), both outputs x batch. Identity layers write out
  // directly and leave pre alone (it may be empty).
  void forward(const Eigen::Ref<const Matrix>& input, Eigen::Ref<Matrix> pre,
               Eigen::Ref<Matrix> out) const {
    activate_product(pre, out, [&](Eigen::Ref<Matrix> c) { gemm_nn<Scalar>(c, weight, input, bias.data()); });
  }

  // forward() of input = input_t^T (batch x inputs): a batch stored feature-major, read in
  // place, with forward()'s numbers.
  void forward_transposed(const Eigen::Ref<const Matrix>& input_t, Eigen::Ref<Matrix> pre,
                          Eigen::Ref<Matrix> out) const {
    activate_product(pre, out, [&](Eigen::Ref<Matrix> c) { gemm_nt<Scalar>(c, weight, input_t, bias.data()); });
  }

  // From delta = dL/d(pre) (outputs x batch) and the layer's input: weight_grad = delta
  // input^T and bias_grad = row sums of delta, overwritten (not accumulated).
  void parameter_gradient(const Eigen::Ref<const Matrix>& input,
                          const Eigen::Ref<const Matrix>& delta, Eigen::Ref<Matrix> weight_grad,
                          Eigen::Ref<Vector> bias_grad) const {
    gemm_nt<Scalar>(weight_grad, delta, input);
    row_sums(delta, bias_grad);
  }

  // d_input = (dL/d input rows first .. first + d_input.rows()) = W[:, those]^T delta.
  // weight_t is scratch of at least d_input.rows() x outputs: the kernel wants the
  // transposed weight with contiguous columns, and copying it is cheap next to the product.
  void input_gradient(const Eigen::Ref<const Matrix>& delta, Eigen::Ref<Matrix> weight_t,
                      Eigen::Ref<Matrix> d_input, Index first_input = 0) const {
    const Index rows = d_input.rows();
    auto wt = weight_t.topLeftCorner(rows, output_size());
    wt = weight.middleCols(first_input, rows).transpose();
    gemm_nn<Scalar>(d_input, wt, delta);
  }
 private:
  // sums = delta's row sums. In WebAssembly, Eigen 3.4 (no SIMD backend there) sums each
  // row on its own with a stride of a column; four rows a vector, summed column after
  // column, add in Eigen's order (x0 + x1 + ... left to right), so the same values.
  static void row_sums(const Eigen::Ref<const Matrix>& delta, Eigen::Ref<Vector> sums) {
#if defined(__wasm_simd128__)
    if constexpr (std::is_same_v<Scalar, float>) {
      using V = gemm_detail::Wide<float>;
      const Index rows = delta.rows(), cols = delta.cols(), ld = delta.outerStride();
      Index r = 0;
      for (; cols > 0 && r + gemm_detail::kLanes<float> <= rows; r += gemm_detail::kLanes<float>) {
        const float* column = delta.data() + r;
        V acc = gemm_detail::load<V>(column);
        for (Index j = 1; j < cols; ++j) acc += gemm_detail::load<V>(column += ld);
        gemm_detail::store(sums.data() + r, acc);
      }
      if (r < rows) sums.tail(rows - r).noalias() = delta.bottomRows(rows - r).rowwise().sum();
      return;
    }
#endif
    sums.noalias() = delta.rowwise().sum();
  }

  // product(c) writes W input + b into c: into pre and then out = f(pre), or into out
  // directly for an identity layer.
  template <class Product>
  void activate_product(Eigen::Ref<Matrix> pre, Eigen::Ref<Matrix> out, Product product) const {
    if (activation == Activation::identity) {
      product(out);
      return;
    }
    product(pre);
    activate<Scalar>(activation, pre, out);
  }
};

}  // namespace rotorlab::nn
