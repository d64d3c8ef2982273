// Half-precision conversions over ranges of a tensor (half.hpp), for the MLP kernels' fp16
// tensors and pack_half.
#include <cstdint>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "core/threads.hpp"
#include "cpu_ref/half.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {
namespace {
// Where the CPU's vector path is AVX2 or wider, the conversions are
// F16C's (8 at a time; element e of a half tensor is its e-th 16-bit value, little-endian):
// exact widening, and after the same saturation IEEE round-to-nearest-even narrowing, NaN
// quieted with its top payload bits, fp32 subnormals read as zero: half.hpp's bits (the
// kernel check holds both against lavapipe: STINR_CPU_VECTOR_LANES=4 runs the scalar ones).
void widen_scalar(const float* packed, size_t e0, size_t n, float* out) {
  for (size_t k = 0; k < n; ++k) out[k] = half_at(packed, e0 + k);
}
void narrow_scalar(const float* v, size_t n, float* packed, size_t e0) {
  for (size_t k = 0; k < n; k += 2) packed[(e0 + k) / 2] = pack2(v[k], v[k + 1]);
}
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target("avx2,f16c"))) void widen_f16c(const float* packed, size_t e0, size_t n, float* out) {
  const auto* h = reinterpret_cast<const unsigned char*>(packed) + 2 * e0;
  size_t k = 0;
  for (; k + 8 <= n; k += 8)
    _mm256_storeu_ps(out + k, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(h + 2 * k))));
  widen_scalar(packed, e0 + k, n - k, out + k);
}
__attribute__((target("avx2,f16c"))) void narrow_f16c(const float* v, size_t n, float* packed, size_t e0) {
  auto* h = reinterpret_cast<unsigned char*>(packed) + 2 * e0;
  const __m256 hi = _mm256_set1_ps(kHalfMax), lo = _mm256_set1_ps(-kHalfMax);
  size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    // min/max return their second operand when either is NaN: NaN passes, as in half_bits.
    const __m256 c = _mm256_max_ps(lo, _mm256_min_ps(hi, _mm256_loadu_ps(v + k)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(h + 2 * k), _mm256_cvtps_ph(c, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC));
  }
  narrow_scalar(v + k, n - k, packed, e0 + k);
}
bool f16c() { return vector_lanes() >= 8 && __builtin_cpu_supports("f16c"); }
#else
void widen_f16c(const float* packed, size_t e0, size_t n, float* out) { widen_scalar(packed, e0, n, out); }
void narrow_f16c(const float* v, size_t n, float* packed, size_t e0) { narrow_scalar(v, n, packed, e0); }
bool f16c() { return false; }
#endif

}  // namespace

std::vector<float> widened_halves(const float* packed, size_t n) {
  std::vector<float> v(n);
  parallel_for(n, [&](size_t e0, size_t e1) { widen_halves(packed, e0, e1 - e0, v.data() + e0); }, 4096);
  return v;
}

void widen_halves(const float* packed, size_t e0, size_t n, float* out) {
  static const bool fast = f16c();
  (fast ? widen_f16c : widen_scalar)(packed, e0, n, out);
}
void narrow_halves(const float* v, size_t n, float* packed, size_t e0) {
  static const bool fast = f16c();
  (fast ? narrow_f16c : narrow_scalar)(v, n, packed, e0);
}

}  // namespace stinr::cpu_ref
