#pragma once
// What the network and trainer tests share: every activation, random matrices with entries
// uniform in [-scale, scale], and a network's parameters as one list (to compare two runs).
#include <Eigen/Core>
#include <random>
#include <vector>

#include "core/nn/mlp.hpp"

namespace rotorlab::nn::test {

constexpr Activation kAllActivations[] = {Activation::identity, Activation::tanh, Activation::fast_tanh};

template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> random_matrix(Eigen::Index rows, Eigen::Index cols, double scale,
                                                                    std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = Scalar(u(rng));
  return m;
}

inline std::vector<float> parameters(const Mlp<float>& net) {
  std::vector<float> out;
  net.for_each_parameter([&](auto values, ParameterKind) { out.insert(out.end(), values.data(), values.data() + values.size()); });
  return out;
}

}  // namespace rotorlab::nn::test
