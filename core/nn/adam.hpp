// Adam with bias correction and the reference implementation's weight decay rule.
//
// Per parameter p with gradient g, at step t (1-based):
//   m = beta1 m + (1 - beta1) g,   v = beta2 v + (1 - beta2) g^2
//   p -= lr * (m / (1 - beta1^t)) / (sqrt(v / (1 - beta2^t)) + epsilon) + decay(p)
// with decay(p) = p * weight_decay / 2 for weights (the pre-step p, not scaled by the
// learning rate and not part of the moments) and 0 for biases.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "core/nn/mlp.hpp"

namespace rotorlab::nn {

struct AdamConfig {
  double learning_rate = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
  double weight_decay = 1e-4;  // weights only, see the top of this file
};

template <typename Scalar = float>
struct AdamState {
  MlpGradient<Scalar> first_moment;   // m, shaped like the network
  MlpGradient<Scalar> second_moment;  // v
  std::int64_t step = 0;              // updates taken so far

  // For checkpoints: f(Eigen::Map<Vector>, ParameterKind) over every m tensor, then every v
  // tensor, each in the network's parameter order. step is not included.
  template <class F>
  void for_each_tensor(F&& f) {
    first_moment.for_each_parameter(f);
    second_moment.for_each_parameter(f);
  }
  template <class F>
  void for_each_tensor(F&& f) const {
    first_moment.for_each_parameter(f);
    second_moment.for_each_parameter(f);
  }
};

template <typename Scalar = float>
class Adam {
 public:
  Adam() = default;
  explicit Adam(const Mlp<Scalar>& net, AdamConfig config = {})
      : config_(config), state_{MlpGradient<Scalar>(net), MlpGradient<Scalar>(net), 0} {}

  // One update of net from grad (shaped like net). Allocates nothing.
  void step(Mlp<Scalar>& net, const MlpGradient<Scalar>& grad) {
    if (!same_shape(net, grad) || !same_shape(net, state_.first_moment) ||
        !same_shape(net, state_.second_moment))
      throw std::invalid_argument("Adam::step: gradient or state not shaped like the network");
    ++state_.step;
    const double t = static_cast<double>(state_.step);
    const Coefficients k{Scalar(config_.learning_rate),
                         Scalar(config_.beta1),
                         Scalar(config_.beta2),
                         Scalar(1.0 - std::pow(config_.beta1, t)),
                         Scalar(1.0 - std::pow(config_.beta2, t)),
                         Scalar(config_.epsilon)};
    const Scalar weight_decay = Scalar(config_.weight_decay / 2.0);
    for (int l = 0; l < net.layer_count(); ++l) {
      auto& layer = net.layer(l);
      auto& m = state_.first_moment.layers[l];
      auto& v = state_.second_moment.layers[l];
      const auto& g = grad.layers[l];
      update(k, weight_decay, layer.weight.size(), layer.weight.data(), g.weight.data(),
             m.weight.data(), v.weight.data());
      update(k, Scalar(0), layer.bias.size(), layer.bias.data(), g.bias.data(), m.bias.data(),
             v.bias.data());
    }
  }

  // Zero moments and step count, as freshly constructed.
  void reset() {
    state_.first_moment.set_zero();
    state_.second_moment.set_zero();
    state_.step = 0;
  }

  AdamConfig& config() { return config_; }
  const AdamConfig& config() const { return config_; }
  AdamState<Scalar>& state() { return state_; }
  const AdamState<Scalar>& state() const { return state_; }

 private:
  using Array = Eigen::Array<Scalar, Eigen::Dynamic, 1>;

  struct Coefficients {
    Scalar learning_rate, beta1, beta2, correction1, correction2, epsilon;
  };

  static void update(const Coefficients& k, Scalar decay, Eigen::Index n, Scalar* param,
                     const Scalar* grad, Scalar* first, Scalar* second) {
    Eigen::Map<Array> p(param, n), m(first, n), v(second, n);
    const Eigen::Map<const Array> g(grad, n);
    m = k.beta1 * m + (Scalar(1) - k.beta1) * g;
    v = k.beta2 * v + (Scalar(1) - k.beta2) * g.square();
    p -= k.learning_rate * (m / k.correction1) / ((v / k.correction2).sqrt() + k.epsilon) +
         decay * p;
  }

  AdamConfig config_;
  AdamState<Scalar> state_;
};

}  // namespace rotorlab::nn
