#include "core/rl/gemm_benchmark.hpp"

#include <algorithm>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "core/nn/flop_count.hpp"
#include "core/nn/fma_peak.hpp"
#include "core/nn/mlp.hpp"
#include "core/util/cpu_clock.hpp"

namespace rotorlab {
namespace {


using Matrix = Eigen::MatrixXf;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Kernel samples last about this long, in this thread's CPU time; each is paired with a
// peak sample as long, so what a shared machine's neighbours still cost (caches, a
// shared core) weighs on both alike.
constexpr double kSampleSeconds = 0.005;
using Layer = nn::DenseLayer<float>;

enum class Pass { forward, input_gradient, weight_gradient };
const char* pass_name(Pass p) {
  switch (p) {
    case Pass::forward: return "forward";
    case Pass::input_gradient: return "input gradient";
    case Pass::weight_gradient: return "weight gradient";
  }
  return "";
}

// One kernel call on one layer shape, with its own operands, and how many times each
// update runs it (both critics, both actor halves).
struct Kernel {
  std::string network;
  Layer layer;
  Pass pass;
  int batch;
  int input_rows;  // input gradient: the rows asked for
  int per_critic_update = 0, per_actor_update = 0;
  Matrix input, pre, out, delta, weight_t, d_input, weight_grad;
  Eigen::VectorXf bias_grad;
  std::vector<double> seconds;  // per call, one sample per repeat
  std::vector<double> of_peak;  // each sample's GFLOP/s over the peak sampled just before it

  double flops() const {
    const int rows = pass == Pass::input_gradient ? input_rows : static_cast<int>(layer.output_size());
    const int depth = pass == Pass::input_gradient ? static_cast<int>(layer.output_size()) : static_cast<int>(layer.input_size());
    return pass == Pass::weight_gradient ? nn::product_flops(layer.output_size(), batch, layer.input_size())
                                         : nn::product_flops(rows, depth, batch);
  }
  void allocate(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const auto random = [&](Eigen::Index r, Eigen::Index c) { return Matrix(Matrix::NullaryExpr(r, c, [&] { return u(rng); })); };
    const Eigen::Index in = layer.input_size(), out_rows = layer.output_size();
    input = random(in, batch);
    pre = Matrix(out_rows, batch);
    out = Matrix(out_rows, batch);
    delta = random(out_rows, batch);
    weight_t = Matrix(in, out_rows);
    d_input = Matrix(input_rows, batch);
    weight_grad = Matrix(out_rows, in);
    bias_grad = Eigen::VectorXf(out_rows);
  }
  void call() {
    switch (pass) {
      case Pass::forward: layer.forward(input, pre, out); return;
      case Pass::input_gradient: layer.input_gradient(delta, weight_t, d_input); return;
      case Pass::weight_gradient: layer.parameter_gradient(input, delta, weight_grad, bias_grad); return;
    }
  }
  // CPU seconds per call (util/cpu_clock.hpp) over about 5 ms of calls.
  void sample() {
    const auto time = [&](int calls) {
      const double start = thread_cpu_seconds();
      for (int i = 0; i < calls; ++i) call();
      return (thread_cpu_seconds() - start) / calls;
    };
    const double once = time(3);
    const int calls = std::max(1, static_cast<int>(kSampleSeconds / std::max(once, 1e-9)));
    seconds.push_back(time(calls));
  }
  double median_seconds() const { return median(seconds); }
  double gflops() const { return flops() / median_seconds() * 1e-9; }
  double fraction_of_peak() const { return median(of_peak); }
};

// The kernels of TD3's updates (core/rl/td3.cpp), deduplicated, with their use counts.
class KernelSet {
 public:
  explicit KernelSet(const TrainingConfig& config) {
    const int h = config.hidden_units, b = config.td3.batch_size, half = b / 2;
    const int actor_in = config.mdp.actor_observation_dim(), action = MdpConfig::action_dim();
    const int critic_in = config.mdp.critic_observation_dim() + action;
    const nn::Mlp<float> actor({actor_in, h, h, action}, config.activation, config.activation);
    const nn::Mlp<float> critic({critic_in, h, h, 1}, config.activation, nn::Activation::identity);
    // Per critic update: the targets (the target action and both target critics), of one
    // shared batch in two halves or of each critic's own batch; then for each critic its
    // forward and its backward with parameters.
    if (config.td3.shared_critic_batch) {
      add_forward("actor", actor, half, 2, 0);
      add_forward("critic", critic, half, 2 * 2, 0);
    } else {
      add_forward("actor", actor, b, 2, 0);
      add_forward("critic", critic, b, 2 * 2, 0);
    }
    add_forward("critic", critic, b, 2, 0);
    add_backward("critic", critic, b, true, 0, 2, 0);
    // Per actor update, for each half batch: actor forward, critic forward, the critic's
    // gradient to its action rows, the actor's backward with parameters.
    add_forward("actor", actor, half, 0, 2);
    add_forward("critic", critic, half, 0, 2);
    add_backward("critic", critic, half, false, action, 0, 2);
    add_backward("actor", actor, half, true, 0, 0, 2);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const auto uniform = [&] { return u(rng); };
    for (Kernel& k : kernels_) {
      k.layer.init(uniform);
      k.allocate(rng);
    }
  }
  std::vector<Kernel>& kernels() { return kernels_; }

  // Products of one update: FLOPs and seconds, each kernel times its use count.
  struct Total {
    double flops = 0, seconds = 0;
  };
  Total critic_update() const { return total([](const Kernel& k) { return k.per_critic_update; }); }
  Total actor_update() const { return total([](const Kernel& k) { return k.per_actor_update; }); }

 private:
  void add(const std::string& network, const Layer& layer, Pass pass, int batch, int input_rows, int critic_uses,
           int actor_uses) {
    for (Kernel& k : kernels_)
      if (k.network == network && k.pass == pass && k.batch == batch && k.input_rows == input_rows &&
          k.layer.input_size() == layer.input_size() && k.layer.output_size() == layer.output_size()) {
        k.per_critic_update += critic_uses;
        k.per_actor_update += actor_uses;
        return;
      }
    kernels_.push_back({network, layer, pass, batch, input_rows, critic_uses, actor_uses, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}});
  }
  void add_forward(const std::string& network, const nn::Mlp<float>& net, int batch, int critic_uses, int actor_uses) {
    for (int l = 0; l < net.layer_count(); ++l) add(network, net.layer(l), Pass::forward, batch, 0, critic_uses, actor_uses);
  }
  // As Mlp::backward: weight gradients (with_parameters), input gradients above the first
  // layer and, for the first, the first_layer_rows asked for.
  void add_backward(const std::string& network, const nn::Mlp<float>& net, int batch, bool with_parameters,
                    int first_layer_rows, int critic_uses, int actor_uses) {
    for (int l = net.layer_count() - 1; l >= 0; --l) {
      const Layer& layer = net.layer(l);
      if (with_parameters) add(network, layer, Pass::weight_gradient, batch, 0, critic_uses, actor_uses);
      const int rows = l > 0 ? static_cast<int>(layer.input_size()) : first_layer_rows;
      if (rows > 0) add(network, layer, Pass::input_gradient, batch, rows, critic_uses, actor_uses);
    }
  }
  Total total(const std::function<int(const Kernel&)>& uses) const {
    Total t;
    for (const Kernel& k : kernels_) {
      t.flops += uses(k) * k.flops();
      t.seconds += uses(k) * k.median_seconds();
    }
    return t;
  }

  std::vector<Kernel> kernels_;
};

const char* simd_name() {
#if defined(__AVX512F__)
  return "AVX-512";
#elif defined(__AVX__)
  return "AVX2";
#elif defined(__wasm_simd128__)
  return "SIMD128";
#else
  return "SSE";
#endif
}

}  // namespace

nlohmann::json gemm_benchmark(const TrainingConfig& config, int repeats) {
  KernelSet set(config);
  std::vector<double> peaks;
  for (int r = 0; r < repeats; ++r)
    for (Kernel& k : set.kernels()) {
      peaks.push_back(nn::fma_peak_sample(kSampleSeconds));
      k.sample();
      k.of_peak.push_back(k.flops() / k.seconds.back() * 1e-9 / peaks.back());
    }
  const double peak = median(peaks);
  const auto summary = [&](const KernelSet::Total& t) {
    return nlohmann::json{{"flops", t.flops}, {"seconds", t.seconds}, {"gflops", t.flops / t.seconds * 1e-9},
                          {"fraction_of_peak", t.flops / t.seconds * 1e-9 / peak}};
  };
  nlohmann::json kernels = nlohmann::json::array();
  for (const Kernel& k : set.kernels())
    kernels.push_back({{"network", k.network},
                       {"layer", std::to_string(k.layer.input_size()) + "->" + std::to_string(k.layer.output_size())},
                       {"inputs", k.layer.input_size()}, {"outputs", k.layer.output_size()}, {"batch", k.batch},
                       {"pass", pass_name(k.pass)}, {"input_rows", k.input_rows}, {"flops", k.flops()},
                       {"gflops", k.gflops()}, {"fraction_of_peak", k.fraction_of_peak()},
                       {"per_critic_update", k.per_critic_update}, {"per_actor_update", k.per_actor_update}});
  return {{"simd", simd_name()},
          {"lanes", nn::gemm_detail::kLanes<float>},
          {"peak_gflops", peak},
          {"repeats", repeats},
          {"kernels", kernels},
          {"critic_update", summary(set.critic_update())},
          {"actor_update", summary(set.actor_update())}};
}

}  // namespace rotorlab
