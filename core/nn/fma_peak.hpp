// The core's fp32 arithmetic limit on one thread: a loop of independent fused multiply-adds
// on registers only, as wide as the matrix kernels' vectors (gemm.hpp: AVX-512 here,
// SIMD128 in WebAssembly, where a multiply-add is two instructions). No loads and enough
// independent chains to hide the FMA latency, so nothing but the FMA units limits it: the
// number the kernels' and the trainer's GFLOP/s are compared with.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/nn/gemm.hpp"
#include "core/util/cpu_clock.hpp"

namespace rotorlab::nn {

// Chains to cover FMA latency x FMA ports (4 x 2 on current x86), few enough to stay in
// registers (16 of 32 zmm; 12 of 16 ymm or xmm elsewhere).
inline constexpr int kFmaChains = gemm_detail::kSimdBytes == 64 ? 16 : 12;
inline constexpr double kFlopsPerFmaIteration = 2.0 * kFmaChains * gemm_detail::kLanes<float>;

// GFLOP/s (2 per multiply-add) of `iterations` passes over the chains, per second of
// this thread's CPU time (util/cpu_clock.hpp).
// Not inlined, so that it stays a function of its own in WebAssembly, which the engine
// optimises once it has been called often (fma_peak_sample).
[[gnu::noinline]] inline double fma_loop_gflops(std::int64_t iterations) {
  using V = gemm_detail::Wide<float>;
  V acc[kFmaChains];
  for (int c = 0; c < kFmaChains; ++c) acc[c] = V{} + 1.0f + 0.001f * static_cast<float>(c);
  // A scale just under 1 and a small addend: the values stay finite and normal forever.
  // Read through volatile, so the compiler keeps them in registers instead of folding
  // them into a memory operand of every FMA.
  volatile float scale_value = 0.999999f, add_value = 1e-6f;
  const V scale = V{} + scale_value, add = V{} + add_value;
  const double start = thread_cpu_seconds();
  for (std::int64_t i = 0; i < iterations; ++i)
    for (int c = 0; c < kFmaChains; ++c) acc[c] = gemm_detail::multiply_add(add, acc[c], scale);
  const double seconds = thread_cpu_seconds() - start;
  V sum{};
  for (int c = 0; c < kFmaChains; ++c) sum += acc[c];
  volatile float sink = sum[0];  // depends on every chain, so the loop stays
  (void)sink;
  return kFlopsPerFmaIteration * static_cast<double>(iterations) / seconds * 1e-9;
}

// One sample of about `seconds` (sized by a short loop first). The probe runs several
// times: a WebAssembly engine first runs a function as baseline code and optimises it
// only for later calls, so one long call would time the baseline (a quarter of the
// optimised speed in V8), while the kernels, called thousands of times, run optimised.
inline double fma_peak_sample(double seconds) {
  double probe = 0;
  for (int i = 0; i < 8; ++i) probe = fma_loop_gflops(100000);
  return fma_loop_gflops(static_cast<std::int64_t>(seconds * probe * 1e9 / kFlopsPerFmaIteration) + 1);
}

// Median of `repeats` samples of about 20 ms.
inline double fma_peak_gflops(int repeats) {
  std::vector<double> samples;
  for (int r = 0; r < repeats; ++r) samples.push_back(fma_peak_sample(0.02));
  std::sort(samples.begin(), samples.end());
  return samples[samples.size() / 2];
}

}  // namespace rotorlab::nn
