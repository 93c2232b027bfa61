#pragma once
// GFLOP/s of the matrix kernels on the shapes TD3 runs (the configuration's networks and
// batch: every layer's forward, input gradient and weight gradient as the updates call
// them), beside the one-thread FMA peak measured in the same process (nn/fma_peak.hpp),
// and the same for a whole critic and actor update's products, each kernel weighted by
// how often an update runs it. Plain C++: `rotorlab bench gemm` prints it, and the
// WebAssembly module runs it where the page trains, so both know their distance to their
// own limit.
#include <nlohmann/json.hpp>

#include "core/rl/training_config.hpp"

namespace rotorlab {

// {simd, lanes, peak_gflops, repeats, kernels: [{network, layer, inputs, outputs, batch,
// pass, input_rows, flops, gflops, fraction_of_peak, per_critic_update, per_actor_update}],
// critic_update and actor_update: {flops, seconds, gflops, fraction_of_peak}}; medians of
// `repeats` samples.
nlohmann::json gemm_benchmark(const TrainingConfig& config, int repeats);

}  // namespace rotorlab
