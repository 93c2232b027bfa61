// Multilayer perceptron: a chain of DenseLayers with one hidden and one output activation.
//
// Batches are column-major features x batch matrices (one sample per column), so a
// critic input can be assembled by writing observation rows and action rows into one
// matrix, and the gradient w.r.t. just the action rows can be asked for.
//
// Buffers live outside the network: an MlpWorkspace holds one forward pass's
// pre-activations and activations (and the backward pass's scratch) for up to max_batch
// samples, so forward and backward allocate nothing once it exists. A network can have
// several workspaces (e.g. one for s and one for s'); forward and backward are const and
// write only to the workspace and gradient, so threads may share a network as long as
// each has its own workspace.
//
// Gradients are overwritten, not accumulated, and are gradients of whatever d_output
// describes: for a mean loss over the batch, d_output already carries the 1/batch.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <vector>

#include "core/nn/activation.hpp"
#include "core/nn/dense_layer.hpp"

namespace rotorlab::nn {

template <typename Scalar>
class Mlp;

// Same shapes and enumeration order as the network's parameters. Also used for Adam's
// moments.
template <typename Scalar = float>
struct MlpGradient {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  struct Layer {
    Matrix weight;
    Vector bias;
  };
  std::vector<Layer> layers;

  MlpGradient() = default;
  explicit MlpGradient(const Mlp<Scalar>& net) {
    for (int l = 0; l < net.layer_count(); ++l) {
      const auto& layer = net.layer(l);
      layers.push_back({Matrix::Zero(layer.output_size(), layer.input_size()),
                        Vector::Zero(layer.output_size())});
    }
  }

  void set_zero() {
    for (Layer& l : layers) {
      l.weight.setZero();
      l.bias.setZero();
    }
  }

  // Adds `other` (the same shapes): the gradient of a loss summed over two halves of a batch.
  void add(const MlpGradient& other) {
    for (size_t l = 0; l < layers.size(); ++l) {
      layers[l].weight += other.layers[l].weight;
      layers[l].bias += other.layers[l].bias;
    }
  }

  // f(Eigen::Map<Vector> values, ParameterKind), per layer weight (column-major) then bias.
  template <class F>
  void for_each_parameter(F&& f) {
    for (Layer& l : layers) {
      f(Eigen::Map<Vector>(l.weight.data(), l.weight.size()), ParameterKind::weight);
      f(Eigen::Map<Vector>(l.bias.data(), l.bias.size()), ParameterKind::bias);
    }
  }
  template <class F>
  void for_each_parameter(F&& f) const {
    for (const Layer& l : layers) {
      f(Eigen::Map<const Vector>(l.weight.data(), l.weight.size()), ParameterKind::weight);
      f(Eigen::Map<const Vector>(l.bias.data(), l.bias.size()), ParameterKind::bias);
    }
  }
};

template <typename Scalar = float>
class MlpWorkspace {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Index = Eigen::Index;

  MlpWorkspace() = default;
  MlpWorkspace(const Mlp<Scalar>& net, Index max_batch) : max_batch_(max_batch) {
    for (int l = 0; l < net.layer_count(); ++l) {
      const auto& layer = net.layer(l);
      const Index out = layer.output_size();
      const Index pre_rows = layer.activation == Activation::identity ? 0 : out;
      layers_.push_back({Matrix(pre_rows, max_batch), Matrix(out, max_batch),
                         Matrix(out, max_batch), Matrix(layer.input_size(), out)});
    }
  }

  Index max_batch() const { return max_batch_; }
  Index batch() const { return batch_; }  // columns of the last forward pass

 private:
  friend class Mlp<Scalar>;
  struct Layer {
    Matrix pre;       // W x + b (empty for identity layers, whose out is the same)
    Matrix out;       // f(pre)
    Matrix delta;     // dL/d(pre) during backward
    Matrix weight_t;  // W^T scratch for the input gradient
  };
  std::vector<Layer> layers_;
  Index max_batch_ = 0;
  Index batch_ = 0;
};

template <typename Scalar = float>
class Mlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Index = Eigen::Index;
  using Layer = DenseLayer<Scalar>;
  using Workspace = MlpWorkspace<Scalar>;
  using Gradient = MlpGradient<Scalar>;
  using OutputView = Eigen::Map<const Matrix>;

  Mlp() = default;
  // sizes = {inputs, hidden..., outputs}, e.g. {146, 64, 64, 4}. Parameters start at zero;
  // call init.
  Mlp(const std::vector<int>& sizes, Activation hidden, Activation output) {
    eigen_assert(sizes.size() >= 2);
    for (std::size_t l = 0; l + 1 < sizes.size(); ++l)
      layers_.emplace_back(sizes[l], sizes[l + 1], l + 2 == sizes.size() ? output : hidden);
  }

  // Every layer in order (see DenseLayer::init).
  template <class Uniform01>
  void init(Uniform01& u) {
    for (Layer& layer : layers_) layer.init(u);
  }

  int layer_count() const { return static_cast<int>(layers_.size()); }
  Layer& layer(int l) { return layers_[l]; }
  const Layer& layer(int l) const { return layers_[l]; }
  Index input_size() const { return layers_.front().input_size(); }
  Index output_size() const { return layers_.back().output_size(); }
  std::vector<int> sizes() const {
    std::vector<int> s{static_cast<int>(input_size())};
    for (const Layer& layer : layers_) s.push_back(static_cast<int>(layer.output_size()));
    return s;
  }

  Index parameter_count() const {
    Index n = 0;
    for (const Layer& layer : layers_) n += layer.weight.size() + layer.bias.size();
    return n;
  }

  // f(Eigen::Map<Vector> values, ParameterKind), per layer weight (column-major) then bias;
  // the order of MlpGradient::for_each_parameter.
  template <class F>
  void for_each_parameter(F&& f) {
    for (Layer& l : layers_) {
      f(Eigen::Map<Vector>(l.weight.data(), l.weight.size()), ParameterKind::weight);
      f(Eigen::Map<Vector>(l.bias.data(), l.bias.size()), ParameterKind::bias);
    }
  }
  template <class F>
  void for_each_parameter(F&& f) const {
    for (const Layer& l : layers_) {
      f(Eigen::Map<const Vector>(l.weight.data(), l.weight.size()), ParameterKind::weight);
      f(Eigen::Map<const Vector>(l.bias.data(), l.bias.size()), ParameterKind::bias);
    }
  }

  // input: input_size x batch, batch <= ws.max_batch(). Returns the output_size x batch
  // result, a view into ws valid until ws is next used.
  OutputView forward(const Eigen::Ref<const Matrix>& input, Workspace& ws) const {
    return forward_pass(input, false, ws);
  }
  // forward(input_t^T, ws) with the same numbers: the batch as batch x input_size, e.g. a
  // batch stored feature-major read in place (the evaluations' environments).
  OutputView forward_transposed(const Eigen::Ref<const Matrix>& input_t, Workspace& ws) const {
    return forward_pass(input_t, true, ws);
  }

  // After forward(input, ws): grad = dL/d(parameters) given d_output = dL/d(output)
  // (output_size x batch). input must be the same matrix, unchanged, as in forward.
  void backward(const Eigen::Ref<const Matrix>& input, Workspace& ws,
                const Eigen::Ref<const Matrix>& d_output, Gradient& grad) const {
    backpropagate(ws, d_output, &input, &grad, nullptr, 0);
  }
  // As above, and d_input = dL/d(input) (input_size x batch).
  void backward(const Eigen::Ref<const Matrix>& input, Workspace& ws,
                const Eigen::Ref<const Matrix>& d_output, Gradient& grad,
                Eigen::Ref<Matrix> d_input) const {
    backpropagate(ws, d_output, &input, &grad, &d_input, 0);
  }
  // Only d_input = dL/d(input rows first_input .. first_input + d_input.rows()), no
  // parameter gradient: what the actor loss needs from the critic (its action rows).
  void backward_input(Workspace& ws, const Eigen::Ref<const Matrix>& d_output,
                      Eigen::Ref<Matrix> d_input, Index first_input = 0) const {
    backpropagate(ws, d_output, nullptr, nullptr, &d_input, first_input);
  }

 private:
  OutputView forward_pass(const Eigen::Ref<const Matrix>& input, bool transposed, Workspace& ws) const {
    const Index batch = transposed ? input.rows() : input.cols();
    require((transposed ? input.cols() : input.rows()) == input_size() && batch <= ws.max_batch_ &&
                ws.layers_.size() == layers_.size(),
            "Mlp::forward: input rows, batch or workspace do not fit this network");
    ws.batch_ = batch;
    for (int l = 0; l < layer_count(); ++l) {
      auto& buffers = ws.layers_[l];
      if (l == 0 && transposed)
        layers_[l].forward_transposed(input, buffers.pre.leftCols(batch), buffers.out.leftCols(batch));
      else if (l == 0)
        layers_[l].forward(input, buffers.pre.leftCols(batch), buffers.out.leftCols(batch));
      else
        layers_[l].forward(ws.layers_[l - 1].out.leftCols(batch), buffers.pre.leftCols(batch),
                           buffers.out.leftCols(batch));
    }
    return OutputView(ws.layers_.back().out.data(), output_size(), batch);
  }

  using ConstView = Eigen::Map<const Matrix, 0, Eigen::OuterStride<>>;

  // Shape errors would write past the workspace, so they are checked in every build.
  static void require(bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(what);
  }

  // grad/input and d_input are optional (null). Walks the layers backwards carrying
  // delta = dL/d(pre) of the current layer, stored in the workspace (or, for an identity
  // output layer, d_output itself).
  void backpropagate(Workspace& ws, const Eigen::Ref<const Matrix>& d_output,
                     const Eigen::Ref<const Matrix>* input, Gradient* grad,
                     Eigen::Ref<Matrix>* d_input, Index first_input) const {
    const Index batch = ws.batch_;
    const int last = layer_count() - 1;
    require(ws.layers_.size() == layers_.size() && (!grad || same_shape(*this, *grad)) &&
                d_output.rows() == output_size() && d_output.cols() == batch &&
                (!input || input->cols() == batch) &&
                (!d_input || (d_input->cols() == batch && first_input >= 0 &&
                              first_input + d_input->rows() <= input_size())),
            "Mlp::backward: shapes do not match the network or the last forward pass");

    const Scalar* delta_data = d_output.data();
    Index delta_stride = d_output.outerStride();
    if (layers_[last].activation != Activation::identity) {
      auto& buffers = ws.layers_[last];
      auto delta = buffers.delta.leftCols(batch);
      delta = d_output;
      multiply_by_derivative<Scalar>(layers_[last].activation, buffers.pre.leftCols(batch),
                                     buffers.out.leftCols(batch), delta);
      delta_data = buffers.delta.data();
      delta_stride = buffers.delta.outerStride();
    }

    for (int l = last; l >= 0; --l) {
      const Layer& layer = layers_[l];
      const ConstView delta(delta_data, layer.output_size(), batch,
                            Eigen::OuterStride<>(delta_stride));
      if (grad) {
        auto& g = grad->layers[l];
        if (l == 0)
          layer.parameter_gradient(*input, delta, g.weight, g.bias);
        else
          layer.parameter_gradient(ws.layers_[l - 1].out.leftCols(batch), delta, g.weight,
                                   g.bias);
      }
      if (l > 0) {
        auto& below = ws.layers_[l - 1];
        auto below_delta = below.delta.leftCols(batch);
        layer.input_gradient(delta, ws.layers_[l].weight_t, below_delta);
        multiply_by_derivative<Scalar>(layers_[l - 1].activation, below.pre.leftCols(batch),
                                       below.out.leftCols(batch), below_delta);
        delta_data = below.delta.data();
        delta_stride = below.delta.outerStride();
      } else if (d_input) {
        layer.input_gradient(delta, ws.layers_[0].weight_t, *d_input, first_input);
      }
    }
  }

  std::vector<Layer> layers_;
};

// Same layer count and layer shapes (checked without allocating).
template <typename Scalar>
bool same_shape(const Mlp<Scalar>& a, const Mlp<Scalar>& b) {
  if (a.layer_count() != b.layer_count()) return false;
  for (int l = 0; l < a.layer_count(); ++l)
    if (a.layer(l).input_size() != b.layer(l).input_size() ||
        a.layer(l).output_size() != b.layer(l).output_size())
      return false;
  return true;
}
template <typename Scalar>
bool same_shape(const Mlp<Scalar>& net, const MlpGradient<Scalar>& g) {
  if (static_cast<int>(g.layers.size()) != net.layer_count()) return false;
  for (int l = 0; l < net.layer_count(); ++l)
    if (g.layers[l].weight.rows() != net.layer(l).output_size() ||
        g.layers[l].weight.cols() != net.layer(l).input_size() ||
        g.layers[l].bias.size() != net.layer(l).output_size())
      return false;
  return true;
}

// target = polyak * target + (1 - polyak) * source, parameter by parameter.
template <typename Scalar>
void polyak_update(Mlp<Scalar>& target, const Mlp<Scalar>& source, Scalar polyak) {
  if (!same_shape(target, source)) throw std::invalid_argument("polyak_update: shapes differ");
  for (int l = 0; l < target.layer_count(); ++l) {
    auto& t = target.layer(l);
    const auto& s = source.layer(l);
    t.weight = polyak * t.weight + (Scalar(1) - polyak) * s.weight;
    t.bias = polyak * t.bias + (Scalar(1) - polyak) * s.bias;
  }
}

// target's parameters = source's (shapes must match; no allocation).
template <typename Scalar>
void copy_parameters(Mlp<Scalar>& target, const Mlp<Scalar>& source) {
  if (!same_shape(target, source)) throw std::invalid_argument("copy_parameters: shapes differ");
  for (int l = 0; l < target.layer_count(); ++l) {
    target.layer(l).weight = source.layer(l).weight;
    target.layer(l).bias = source.layer(l).bias;
  }
}

}  // namespace rotorlab::nn
