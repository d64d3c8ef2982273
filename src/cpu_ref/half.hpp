#pragma once
// Half-precision storage on the CPU (the layout of op_params.hpp, "Half-precision storage"):
// the conversions of shaders/common/half.glsl, in the same integer arithmetic, so both faces
// store the same bits on every device (a GPU's own packHalf2x16 may round toward zero, and its
// unpackHalf2x16 may flush subnormal halves). Narrowing: saturate at +-65504, then IEEE
// binary16 rounding to nearest even, subnormals kept, NaN kept quiet with its top payload bits.
// Widening is exact.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "ops/op_params.hpp"

namespace stinr::cpu_ref {

inline uint16_t half_bits(float v) {
  const float c = v > kHalfMax ? kHalfMax : v < -kHalfMax ? -kHalfMax : v;  // NaN passes
  uint32_t x;
  std::memcpy(&x, &c, 4);
  const uint32_t sign = (x >> 16) & 0x8000u, ax = x & 0x7FFFFFFFu;
  if (ax > 0x7F800000u) return uint16_t(sign | 0x7E00u | ((ax >> 13) & 0x3FFu));  // NaN
  if (ax >= 0x38800000u) {  // a normal half (>= 2^-14): rebias the exponent, round 13 bits off
    const uint32_t h = (ax - 0x38000000u) >> 13, rem = ax & 0x1FFFu;
    return uint16_t(sign | (h + (rem > 0x1000u || (rem == 0x1000u && (h & 1u)) ? 1u : 0u)));
  }
  const uint32_t e = ax >> 23;  // a subnormal half (units of 2^-24) or zero
  if (e < 102u) return uint16_t(sign);  // below 2^-25 (fp32 subnormals included): zero
  const uint32_t m = (ax & 0x7FFFFFu) | 0x800000u, shift = 126u - e, h = m >> shift;
  const uint32_t rem = m & ((1u << shift) - 1u), halfway = 1u << (shift - 1u);
  return uint16_t(sign | (h + (rem > halfway || (rem == halfway && (h & 1u)) ? 1u : 0u)));
}
inline float half_value(uint16_t u) {
  const uint32_t sign = uint32_t(u & 0x8000u) << 16, e = (u >> 10) & 0x1Fu, m = u & 0x3FFu;
  uint32_t x;
  if (e == 0) {  // zero or subnormal: m 2^-24, exact in fp32
    const float f = float(m) * 5.9604644775390625e-8f;
    std::memcpy(&x, &f, 4);
    x |= sign;
  } else {
    x = sign | (e == 31 ? 0x7F800000u : (e + 112u) << 23) | (m << 13);
  }
  float f;
  std::memcpy(&f, &x, 4);
  return f;
}
// Element e of a packed half tensor.
inline float half_at(const float* packed, size_t e) {
  uint32_t w;
  std::memcpy(&w, packed + e / 2, 4);
  return half_value(uint16_t(e % 2 ? w >> 16 : w & 0xFFFFu));
}
inline float pack2(float lo, float hi) {
  const uint32_t w = uint32_t(half_bits(lo)) | uint32_t(half_bits(hi)) << 16;
  float f;
  std::memcpy(&f, &w, 4);
  return f;
}

// n elements of a half tensor from element e0 widened into out[0, n); v[0, n) narrowed into
// elements e0.. of a half tensor (e0 and n even: whole words). F16C where the vector path is
// AVX2 or wider, else the functions above: the same bits (half.cpp).
void widen_halves(const float* packed, size_t e0, size_t n, float* out);
// All n halves of `packed` widened (threads over the range).
std::vector<float> widened_halves(const float* packed, size_t n);
void narrow_halves(const float* v, size_t n, float* packed, size_t e0);

}  // namespace stinr::cpu_ref
