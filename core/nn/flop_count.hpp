// The arithmetic of a network's passes in FLOPs, 2 per multiply-add of the matrix
// products (gemm.hpp), counted from the layer shapes exactly as Mlp runs them: forward
// W x per layer, backward the weight gradient delta x^T per layer and the input gradient
// W^T delta per layer above the first (the first only for the input rows asked for).
// Elementwise work (activations, biases, Adam, Polyak averaging) is a few percent of it
// and not counted, so achieved GFLOP/s compare with the FMA peak (fma_peak.hpp).
#pragma once

#include <Eigen/Core>

#include "core/nn/mlp.hpp"

namespace rotorlab::nn {

// One product of a rows x depth matrix by a depth x cols one.
inline double product_flops(Eigen::Index rows, Eigen::Index depth, Eigen::Index cols) {
  return 2.0 * static_cast<double>(rows) * static_cast<double>(depth) * static_cast<double>(cols);
}

template <typename Scalar>
double forward_flops(const Mlp<Scalar>& net, Eigen::Index batch) {
  double flops = 0;
  for (int l = 0; l < net.layer_count(); ++l)
    flops += product_flops(net.layer(l).output_size(), net.layer(l).input_size(), batch);
  return flops;
}

// Mlp::backward (parameter gradient: with_parameters) or backward_input, with d_input_rows
// rows of the input gradient (0: none).
template <typename Scalar>
double backward_flops(const Mlp<Scalar>& net, Eigen::Index batch, bool with_parameters,
                      Eigen::Index d_input_rows) {
  double flops = 0;
  for (int l = 0; l < net.layer_count(); ++l) {
    const auto& layer = net.layer(l);
    if (with_parameters) flops += product_flops(layer.output_size(), batch, layer.input_size());
    const Eigen::Index input_rows = l > 0 ? layer.input_size() : d_input_rows;
    flops += product_flops(input_rows, layer.output_size(), batch);
  }
  return flops;
}

}  // namespace rotorlab::nn
