// The FLOP count behind the achieved GFLOP/s of `bench train` and `bench gemm`: each pass
// counted from its layer shapes, checked against the products written out by hand.
#include "core/nn/flop_count.hpp"

#include <gtest/gtest.h>

namespace rotorlab::nn {
namespace {

TEST(NnFlopCount, ForwardIsTwoFlopsPerWeightPerSample) {
  const Mlp<float> net({3, 5, 2}, Activation::fast_tanh, Activation::identity);
  EXPECT_DOUBLE_EQ(forward_flops(net, 7), 2.0 * 7 * (3 * 5 + 5 * 2));
  EXPECT_DOUBLE_EQ(forward_flops(net, 0), 0.0);
}

TEST(NnFlopCount, BackwardCountsWeightGradientsAndTheInputRowsAskedFor) {
  const Mlp<float> net({3, 5, 2}, Activation::fast_tanh, Activation::identity);
  const double weight_gradients = 2.0 * 7 * (3 * 5 + 5 * 2);
  const double hidden_input_gradient = 2.0 * 7 * 5 * 2;  // layer 2's W^T delta
  EXPECT_DOUBLE_EQ(backward_flops(net, 7, true, 0), weight_gradients + hidden_input_gradient);
  EXPECT_DOUBLE_EQ(backward_flops(net, 7, true, 3),
                   weight_gradients + hidden_input_gradient + 2.0 * 7 * 3 * 5);
  // backward_input: only the gradient of two input rows.
  EXPECT_DOUBLE_EQ(backward_flops(net, 7, false, 2), hidden_input_gradient + 2.0 * 7 * 2 * 5);
}

}  // namespace
}  // namespace rotorlab::nn
