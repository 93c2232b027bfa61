// Network micro-benchmarks at the paper's sizes (actor 146-64-64-4, critic 32-64-64-1,
// batch 256). GFLOP/s counts the multiply-adds of the products only (2 per weight per
// sample and product), not activations or Adam. The Eigen variants run the same products
// through Eigen's own GEMM, for comparison with the hand-written kernels.
#include <benchmark/benchmark.h>

#include <random>

#include "core/nn/adam.hpp"
#include "core/nn/mlp.hpp"

namespace rotorlab::nn {
namespace {

using Matrix = Mlp<float>::Matrix;
constexpr int kBatch = 256;

Mlp<float> make(const std::vector<int>& sizes, Activation output) {
  Mlp<float> net(sizes, Activation::fast_tanh, output);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> dist(0.0f, 1.0f);
  auto u = [&] { return dist(rng); };
  net.init(u);
  return net;
}
Mlp<float> actor() { return make({146, 64, 64, 4}, Activation::fast_tanh); }
Mlp<float> critic() { return make({32, 64, 64, 1}, Activation::identity); }

// Multiply-adds x 2 of one pass over all weights, and of the input-gradient products
// (layers after the first; the first layer's input gradient is skipped).
double forward_flops(const Mlp<float>& net, int batch) {
  double n = 0;
  for (int l = 0; l < net.layer_count(); ++l) n += double(net.layer(l).weight.size());
  return 2.0 * n * batch;
}
double input_gradient_flops(const Mlp<float>& net, int batch) {
  return forward_flops(net, batch) - 2.0 * double(net.layer(0).weight.size()) * batch;
}

void set_gflops(benchmark::State& state, double flops_per_iteration) {
  state.counters["GFLOP/s"] =
      benchmark::Counter(flops_per_iteration * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void forward_only(benchmark::State& state, const Mlp<float>& net) {
  const int batch = int(state.range(0));
  Mlp<float>::Workspace ws(net, batch);
  const Matrix x = Matrix::Random(net.input_size(), batch);
  for (auto _ : state) benchmark::DoNotOptimize(net.forward(x, ws).data());
  set_gflops(state, forward_flops(net, batch));
}

// forward, then backward with parameter gradients (no input gradient), as in a critic
// update or the actor's own backward pass.
void forward_backward(benchmark::State& state, const Mlp<float>& net) {
  const int batch = int(state.range(0));
  Mlp<float>::Workspace ws(net, batch);
  Mlp<float>::Gradient grad(net);
  const Matrix x = Matrix::Random(net.input_size(), batch);
  const Matrix d_out = Matrix::Random(net.output_size(), batch);
  for (auto _ : state) {
    net.forward(x, ws);
    net.backward(x, ws, d_out, grad);
    benchmark::DoNotOptimize(grad.layers[0].weight.data());
  }
  set_gflops(state, 2 * forward_flops(net, batch) + input_gradient_flops(net, batch));
}

void BM_ActorForward(benchmark::State& state) { forward_only(state, actor()); }
void BM_CriticForward(benchmark::State& state) { forward_only(state, critic()); }
void BM_ActorForwardBackward(benchmark::State& state) { forward_backward(state, actor()); }
void BM_CriticForwardBackward(benchmark::State& state) { forward_backward(state, critic()); }
BENCHMARK(BM_ActorForward)->Arg(1)->Arg(kBatch);
BENCHMARK(BM_CriticForward)->Arg(kBatch);
BENCHMARK(BM_ActorForwardBackward)->Arg(kBatch);
BENCHMARK(BM_CriticForwardBackward)->Arg(kBatch);

// The actor loss's path through the critic: forward, then dQ/d(action rows) only.
void BM_CriticActionGradient(benchmark::State& state) {
  const auto net = critic();
  Mlp<float>::Workspace ws(net, kBatch);
  const Matrix x = Matrix::Random(32, kBatch);
  const Matrix d_q = Matrix::Constant(1, kBatch, -1.0f / kBatch);
  Matrix d_action(4, kBatch);
  for (auto _ : state) {
    net.forward(x, ws);
    net.backward_input(ws, d_q, d_action, 28);
    benchmark::DoNotOptimize(d_action.data());
  }
  set_gflops(state, forward_flops(net, kBatch) + input_gradient_flops(net, kBatch) +
                        2.0 * 4 * 64 * kBatch);
}
BENCHMARK(BM_CriticActionGradient);

void BM_AdamStepActor(benchmark::State& state) {
  auto net = actor();
  Adam<float> adam(net);
  Mlp<float>::Gradient grad(net);
  grad.for_each_parameter([](Eigen::Map<Mlp<float>::Vector> g, ParameterKind) { g.setConstant(1e-3f); });
  for (auto _ : state) {
    adam.step(net, grad);
    benchmark::DoNotOptimize(net.layer(0).weight.data());
  }
}
BENCHMARK(BM_AdamStepActor);

// The same forward and backward products through Eigen's GEMM (activations as in Mlp).
void eigen_forward_backward(benchmark::State& state, const Mlp<float>& net) {
  const int batch = int(state.range(0));
  const int layers = net.layer_count();
  std::vector<Matrix> pre(layers), out(layers), delta(layers), d_weight(layers);
  std::vector<Mlp<float>::Vector> d_bias(layers);
  for (int l = 0; l < layers; ++l) {
    pre[l].resize(net.layer(l).output_size(), batch);
    out[l].resize(net.layer(l).output_size(), batch);
    delta[l].resize(net.layer(l).output_size(), batch);
    d_weight[l].resize(net.layer(l).output_size(), net.layer(l).input_size());
    d_bias[l].resize(net.layer(l).output_size());
  }
  const Matrix x = Matrix::Random(net.input_size(), batch);
  const Matrix d_out = Matrix::Random(net.output_size(), batch);
  for (auto _ : state) {
    for (int l = 0; l < layers; ++l) {
      const auto& layer = net.layer(l);
      pre[l].noalias() = layer.weight * (l == 0 ? x : out[l - 1]);
      pre[l].colwise() += layer.bias;
      activate<float>(layer.activation, pre[l], out[l]);
    }
    delta[layers - 1] = d_out;
    multiply_by_derivative<float>(net.layer(layers - 1).activation, pre[layers - 1],
                                  out[layers - 1], delta[layers - 1]);
    for (int l = layers - 1; l >= 0; --l) {
      const auto& layer = net.layer(l);
      d_weight[l].noalias() = delta[l] * (l == 0 ? x : out[l - 1]).transpose();
      d_bias[l] = delta[l].rowwise().sum();
      if (l > 0) {
        delta[l - 1].noalias() = layer.weight.transpose() * delta[l];
        multiply_by_derivative<float>(net.layer(l - 1).activation, pre[l - 1], out[l - 1],
                                      delta[l - 1]);
      }
    }
    benchmark::DoNotOptimize(d_weight[0].data());
  }
  set_gflops(state, 2 * forward_flops(net, batch) + input_gradient_flops(net, batch));
}
void BM_EigenActorForwardBackward(benchmark::State& state) { eigen_forward_backward(state, actor()); }
void BM_EigenCriticForwardBackward(benchmark::State& state) { eigen_forward_backward(state, critic()); }
BENCHMARK(BM_EigenActorForwardBackward)->Arg(kBatch);
BENCHMARK(BM_EigenCriticForwardBackward)->Arg(kBatch);

}  // namespace
}  // namespace rotorlab::nn
