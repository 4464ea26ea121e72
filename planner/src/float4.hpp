#pragma once
// Private: four floats worked by one SSE instruction (SSE2 is the x86-64 baseline), or lane by
// lane elsewhere. Not Eigen's Array4f: with EIGEN_FAST_MATH (its default) Eigen takes a float
// square root from the rsqrtps approximation, which differs between CPU makers and carries no
// error bound; here every operation is the correctly rounded IEEE one, so the lanes' results are
// the same on every machine and the float node bounds' error analysis (quad_box_gaps.hpp) holds.
#include <cstdint>
#include <cstring>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define PRIMGRASP_FLOAT4_SSE2 1
#else
#include <cmath>
#define PRIMGRASP_FLOAT4_SSE2 0
#endif

namespace primgrasp {

struct Float4 {
#if PRIMGRASP_FLOAT4_SSE2
  __m128 v;

  /// From four floats at `p`, 16-byte aligned.
  static Float4 load(const float* p) { return {_mm_load_ps(p)}; }
  static Float4 all(float x) { return {_mm_set1_ps(x)}; }
  friend Float4 operator+(Float4 a, Float4 b) { return {_mm_add_ps(a.v, b.v)}; }
  friend Float4 operator-(Float4 a, Float4 b) { return {_mm_sub_ps(a.v, b.v)}; }
  friend Float4 operator*(Float4 a, Float4 b) { return {_mm_mul_ps(a.v, b.v)}; }
  /// Lane by lane a > b ? a : b (b when either is NaN or both are zeros).
  friend Float4 max(Float4 a, Float4 b) { return {_mm_max_ps(a.v, b.v)}; }
  Float4 abs() const { return {_mm_andnot_ps(_mm_set1_ps(-0.0f), v)}; }
  Float4 sqrt() const { return {_mm_sqrt_ps(v)}; }
  /// To four floats at `p`, 16-byte aligned.
  void store(float* p) const { _mm_store_ps(p, v); }
  /// Per lane i, the bits of max(value, +0) with the low two replaced by i, in ascending order:
  /// keys that sort the lanes as their values up to the two bits dropped (a nonnegative
  /// float's bits order as its value), ties by lane; without the lane bits a key never exceeds
  /// its value's bits. Sorted without branches: each key's rank is the number of keys below
  /// it (the keys are distinct, and below 2^31, so signed compares order them).
  void store_sorted_keys(std::uint32_t* sorted) const {
    const __m128i bits = _mm_castps_si128(_mm_max_ps(v, _mm_setzero_ps()));
    const __m128i keys =
        _mm_or_si128(_mm_and_si128(bits, _mm_set1_epi32(~3)), _mm_set_epi32(3, 2, 1, 0));
    const __m128i above = _mm_add_epi32(
        _mm_add_epi32(_mm_cmpgt_epi32(keys, _mm_shuffle_epi32(keys, _MM_SHUFFLE(0, 3, 2, 1))),
                      _mm_cmpgt_epi32(keys, _mm_shuffle_epi32(keys, _MM_SHUFFLE(1, 0, 3, 2)))),
        _mm_cmpgt_epi32(keys, _mm_shuffle_epi32(keys, _MM_SHUFFLE(2, 1, 0, 3))));
    alignas(16) std::uint32_t key[4];
    alignas(16) std::int32_t rank[4];  // minus the rank (the compares give -1 for true)
    _mm_store_si128(reinterpret_cast<__m128i*>(key), keys);
    _mm_store_si128(reinterpret_cast<__m128i*>(rank), above);
    for (int i = 0; i < 4; ++i) sorted[-rank[i]] = key[i];
  }
#else
  float v[4];

  static Float4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
  static Float4 all(float x) { return {{x, x, x, x}}; }
  template <typename Op>
  static Float4 lanes(Float4 a, Float4 b, Op op) {
    return {{op(a.v[0], b.v[0]), op(a.v[1], b.v[1]), op(a.v[2], b.v[2]), op(a.v[3], b.v[3])}};
  }
  friend Float4 operator+(Float4 a, Float4 b) {
    return lanes(a, b, [](float x, float y) { return x + y; });
  }
  friend Float4 operator-(Float4 a, Float4 b) {
    return lanes(a, b, [](float x, float y) { return x - y; });
  }
  friend Float4 operator*(Float4 a, Float4 b) {
    return lanes(a, b, [](float x, float y) { return x * y; });
  }
  friend Float4 max(Float4 a, Float4 b) {
    return lanes(a, b, [](float x, float y) { return x > y ? x : y; });
  }
  Float4 abs() const {
    return {{std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2]), std::fabs(v[3])}};
  }
  Float4 sqrt() const {
    return {{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])}};
  }
  void store(float* p) const { std::memcpy(p, v, sizeof(v)); }
  void store_sorted_keys(std::uint32_t* sorted) const {
    std::uint32_t key[4];
    for (std::uint32_t i = 0; i < 4; ++i) {
      const float x = v[i] > 0.0f ? v[i] : 0.0f;
      std::uint32_t bits;
      std::memcpy(&bits, &x, sizeof(bits));
      key[i] = (bits & ~std::uint32_t{3}) | i;
    }
    for (int i = 0; i < 4; ++i) {
      int rank = 0;
      for (int j = 0; j < 4; ++j) rank += key[j] < key[i];
      sorted[rank] = key[i];
    }
  }
#endif
};

}  // namespace primgrasp
