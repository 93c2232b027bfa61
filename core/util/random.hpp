#pragma once
// All randomness of rotorlab comes from Rng objects seeded explicitly: the same seed
// gives the same numbers on every run and platform. The generator is xoshiro128+ run
// in 16 independent lanes so that refilling a block of numbers vectorises; uniforms
// and Gaussians are served from those blocks, which keeps per-step sampling to a load.
#include <array>
#include <cstdint>

namespace rotorlab {

class Rng {
 public:
  static constexpr int kLanes = 16;
  static constexpr int kBlock = 256;  // numbers refilled at once

  explicit Rng(uint64_t seed = 0, uint64_t stream = 0);

  // Uniform in [0, 1).
  float uniform() {
    if (uniform_next_ == kBlock) refill_uniform();
    return uniform_block_[uniform_next_++];
  }
  float uniform(float low, float high) { return low + (high - low) * uniform(); }
  // Standard normal.
  float normal() {
    if (normal_next_ == kBlock) refill_normal();
    return normal_block_[normal_next_++];
  }

  // n standard normals, in the same sequence as n calls of normal().
  void fill_normal(float* out, int n);

  bool operator==(const Rng& other) const;

 private:
  void next_bits(uint32_t* out);  // kLanes fresh words
  void refill_uniform();
  void refill_normal();

  alignas(64) std::array<std::array<uint32_t, kLanes>, 4> state_;
  alignas(64) std::array<float, kBlock> uniform_block_;
  alignas(64) std::array<float, kBlock> normal_block_;
  int uniform_next_ = kBlock;
  int normal_next_ = kBlock;
};

}  // namespace rotorlab
