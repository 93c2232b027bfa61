#pragma once
// What the network tests share: random matrices with entries uniform in [-scale, scale].
#include <Eigen/Core>
#include <random>

namespace rotorlab::nn::test {

template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> random_matrix(Eigen::Index rows, Eigen::Index cols, double scale,
                                                                    std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = Scalar(u(rng));
  return m;
}

}  // namespace rotorlab::nn::test
