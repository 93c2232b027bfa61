#include "core/util/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rotorlab {
namespace {

uint64_t splitmix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

inline uint32_t rotl(uint32_t x, int k) { return (x << k) | (x >> (32 - k)); }

// 24 random bits to (0, 1]: never zero, so the logarithm below is finite.
inline float open_unit(uint32_t bits) { return static_cast<float>((bits >> 8) + 1) * (1.0f / 16777216.0f); }
inline float unit(uint32_t bits) { return static_cast<float>(bits >> 8) * (1.0f / 16777216.0f); }

// Natural logarithm for x in (0, 1], written branch-free so the refill loop vectorises
// (libm calls would not). x = m 2^e with m in [sqrt(1/2), sqrt(2)); log m from the
// atanh series in s = (m - 1) / (m + 1), |s| < 0.172, which converges to float precision.
inline float log_unit(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, 4);
  int e = static_cast<int>((bits >> 23) & 0xff) - 127;
  bits = (bits & 0x007fffffu) | 0x3f800000u;  // m in [1, 2)
  float m;
  std::memcpy(&m, &bits, 4);
  const bool big = m > 1.41421356f;
  m = big ? m * 0.5f : m;
  e = big ? e + 1 : e;
  const float s = (m - 1.0f) / (m + 1.0f);
  const float s2 = s * s;
  const float series = 2.0f * s * (1.0f + s2 * (1.0f / 3 + s2 * (1.0f / 5 + s2 * (1.0f / 7 + s2 * (1.0f / 9)))));
  return static_cast<float>(e) * 0.693147181f + series;
}

// cos and sin of 2 pi u for u in [0, 1): reduce to a quadrant and a phase in
// [0, pi/2), evaluate Taylor polynomials there (error below 1e-7), rotate back.
inline void cos_sin_turn(float u, float& c, float& s) {
  const float t = u * 4.0f;
  const int quadrant = static_cast<int>(t);
  const float x = (t - static_cast<float>(quadrant)) * 1.57079633f;
  const float x2 = x * x;
  const float sx = x * (1 - x2 / 6 * (1 - x2 / 20 * (1 - x2 / 42 * (1 - x2 / 72 * (1 - x2 / 110)))));
  const float cx = 1 - x2 / 2 * (1 - x2 / 12 * (1 - x2 / 30 * (1 - x2 / 56 * (1 - x2 / 90 * (1 - x2 / 132)))));
  const float c1 = quadrant == 0 ? cx : quadrant == 1 ? -sx : quadrant == 2 ? -cx : sx;
  const float s1 = quadrant == 0 ? sx : quadrant == 1 ? cx : quadrant == 2 ? -sx : -cx;
  c = c1;
  s = s1;
}

}  // namespace

Rng::Rng(uint64_t seed, uint64_t stream) {
  uint64_t x = seed * 0x2545f4914f6cdd1dull ^ (stream + 0x632be59bd9b4e019ull);
  for (int lane = 0; lane < kLanes; ++lane) {
    for (int word = 0; word < 4; word += 2) {
      const uint64_t z = splitmix64(x);
      state_[word][lane] = static_cast<uint32_t>(z);
      state_[word + 1][lane] = static_cast<uint32_t>(z >> 32) | 1u;  // never all zero
    }
  }
  uniform_block_.fill(0);
  normal_block_.fill(0);
}

void Rng::next_bits(uint32_t* out) {
  auto& s = state_;
#pragma omp simd
  for (int i = 0; i < kLanes; ++i) {
    out[i] = s[0][i] + s[3][i];
    const uint32_t t = s[1][i] << 9;
    s[2][i] ^= s[0][i];
    s[3][i] ^= s[1][i];
    s[1][i] ^= s[2][i];
    s[0][i] ^= s[3][i];
    s[2][i] ^= t;
    s[3][i] = rotl(s[3][i], 11);
  }
}

void Rng::refill_uniform() {
  alignas(64) uint32_t bits[kLanes];
  for (int k = 0; k < kBlock; k += kLanes) {
    next_bits(bits);
#pragma omp simd
    for (int i = 0; i < kLanes; ++i) uniform_block_[k + i] = unit(bits[i]);
  }
  uniform_next_ = 0;
}

// Box-Muller: each pair of uniforms gives two independent standard normals.
void Rng::refill_normal() {
  alignas(64) uint32_t a[kLanes], b[kLanes];
  for (int k = 0; k < kBlock; k += 2 * kLanes) {
    next_bits(a);
    next_bits(b);
#pragma omp simd
    for (int i = 0; i < kLanes; ++i) {
      const float radius = std::sqrt(-2.0f * log_unit(open_unit(a[i])));
      float c, s;
      cos_sin_turn(unit(b[i]), c, s);
      normal_block_[k + i] = radius * c;
      normal_block_[k + kLanes + i] = radius * s;
    }
  }
  normal_next_ = 0;
}

void Rng::fill_normal(float* out, int n) {
  while (n > 0) {
    if (normal_next_ == kBlock) refill_normal();
    const int k = std::min(n, kBlock - normal_next_);
    std::memcpy(out, &normal_block_[normal_next_], static_cast<size_t>(k) * sizeof(float));
    normal_next_ += k;
    out += k;
    n -= k;
  }
}

bool Rng::operator==(const Rng& o) const {
  return state_ == o.state_ && uniform_block_ == o.uniform_block_ && normal_block_ == o.normal_block_ &&
         uniform_next_ == o.uniform_next_ && normal_next_ == o.normal_next_;
}

}  // namespace rotorlab
