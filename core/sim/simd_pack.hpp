#pragma once
// Pack: 16 floats operated on together, one value per environment. The dynamics,
// reward and observation kernels are templates over their scalar type; instantiated
// with Pack they step 16 environments per instruction (AVX-512 natively, four SIMD128
// operations per op in WebAssembly). Compilers do not vectorise the loop over
// environments around such large kernels on their own, so the batch spells it out.
#include <cmath>
#include <cstring>

namespace rotorlab {

struct Pack {
  static constexpr int kWidth = 16;
  typedef float Vector __attribute__((vector_size(64)));
  Vector v;

  Pack() = default;
  Pack(float x) : v(Vector{} + x) {}  // broadcast; implicit so constants mix with packs

  static Pack wrap(Vector x) {
    Pack p;
    p.v = x;
    return p;
  }
  static Pack load(const float* p) {
    Pack r;
    std::memcpy(&r.v, p, sizeof r.v);
    return r;
  }
  void store(float* p) const { std::memcpy(p, &v, sizeof v); }

  friend Pack operator+(Pack a, Pack b) { return wrap(a.v + b.v); }
  friend Pack operator-(Pack a, Pack b) { return wrap(a.v - b.v); }
  friend Pack operator*(Pack a, Pack b) { return wrap(a.v * b.v); }
  friend Pack operator/(Pack a, Pack b) { return wrap(a.v / b.v); }
  friend Pack operator-(Pack a) { return wrap(-a.v); }
  Pack& operator+=(Pack b) { return v += b.v, *this; }
  Pack& operator-=(Pack b) { return v -= b.v, *this; }
  Pack& operator*=(Pack b) { return v *= b.v, *this; }

  friend Pack sqrt(Pack a) {
    Pack r = a;
    for (int i = 0; i < kWidth; ++i) r.v[i] = std::sqrt(a.v[i]);
    return r;
  }
  friend Pack abs(Pack a) { return max(a, -a); }
  friend Pack min(Pack a, Pack b) { return wrap(a.v < b.v ? a.v : b.v); }
  friend Pack max(Pack a, Pack b) { return wrap(a.v > b.v ? a.v : b.v); }
};

// x limited to [low, high], for plain scalars and packs alike (NaN stays NaN for scalars).
template <typename T>
inline T clamp_to(T x, T low, T high) {
  return x < low ? low : x > high ? high : x;
}
inline Pack clamp_to(Pack x, Pack low, Pack high) { return min(max(x, low), high); }

// Writes a value to memory: one float, or a pack to 16 consecutive floats.
inline void put(float* p, float x) { *p = x; }
inline void put(float* p, const Pack& x) { x.store(p); }

}  // namespace rotorlab
