// Half-precision conversions over ranges of a tensor (half.hpp), for the MLP kernels' fp16
// tensors and pack_half.
#include <cstdint>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "cpu_ref/half.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {
namespace {
// Where the CPU's vector path is AVX2 or wider, the conversions are
// F16C's (8 at a time; element e of a half tensor is its e-th 16-bit value, little-endian):
// exact widening, and after the same saturation IEEE round-to-nearest-even narrowing, NaN
// quieted with its top payload bits, fp32 subnormals read as zero: half.hpp's bits (the
// kernel check holds both against lavapipe: STINR_CPU_VECTOR_LANES=4 runs the scalar ones).
void widen_scalar(const float* packed, size_t e0, size_t e1, float* out) {
  for (size_t e = e0; e < e1; ++e) out[e] = half_at(packed, e);
}
void narrow_scalar(const float* v, size_t e0, size_t e1, float* packed) {
  for (size_t e = e0; e < e1; e += 2) packed[e / 2] = pack2(v[e], v[e + 1]);
}
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target("avx2,f16c"))) void widen_f16c(const float* packed, size_t e0, size_t e1, float* out) {
  const auto* h = reinterpret_cast<const unsigned char*>(packed);
  size_t e = e0;
  for (; e + 8 <= e1; e += 8)
    _mm256_storeu_ps(out + e, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(h + 2 * e))));
  widen_scalar(packed, e, e1, out);
}
// e0 even (a row's start), e1 - e0 even.
__attribute__((target("avx2,f16c"))) void narrow_f16c(const float* v, size_t e0, size_t e1, float* packed) {
  auto* h = reinterpret_cast<unsigned char*>(packed);
  const __m256 hi = _mm256_set1_ps(kHalfMax), lo = _mm256_set1_ps(-kHalfMax);
  size_t e = e0;
  for (; e + 8 <= e1; e += 8) {
    // min/max return their second operand when either is NaN: NaN passes, as in half_bits.
    const __m256 c = _mm256_max_ps(lo, _mm256_min_ps(hi, _mm256_loadu_ps(v + e)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(h + 2 * e), _mm256_cvtps_ph(c, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC));
  }
  narrow_scalar(v, e, e1, packed);
}
bool f16c() { return vector_lanes() >= 8 && __builtin_cpu_supports("f16c"); }
#else
void widen_f16c(const float* packed, size_t e0, size_t e1, float* out) { widen_scalar(packed, e0, e1, out); }
void narrow_f16c(const float* v, size_t e0, size_t e1, float* packed) { narrow_scalar(v, e0, e1, packed); }
bool f16c() { return false; }
#endif

}  // namespace

void widen_halves(const float* packed, size_t e0, size_t e1, float* out) {
  static const bool fast = f16c();
  (fast ? widen_f16c : widen_scalar)(packed, e0, e1, out);
}
void narrow_halves(const float* v, size_t e0, size_t e1, float* packed) {
  static const bool fast = f16c();
  (fast ? narrow_f16c : narrow_scalar)(v, e0, e1, packed);
}

}  // namespace stinr::cpu_ref
