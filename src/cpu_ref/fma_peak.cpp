// Mirrors shaders/fma_peak.comp: per element, kFmaChains chains acc_k = fma(acc_k, a, b) from
// x + k, summed in ascending k. std::fma and the AVX2 FMA are one rounding, so both paths give
// the same bits; the shader's fma may round the product on its own (lavapipe does): bounded. Arranged for the CPU's peak: 16 elements at a time (two 8-lane vectors per chain,
// 16 independent vector FMA chains to cover the units' latency) with AVX-512 or AVX2 FMA where
// the CPU has it (checked at run time), else std::fma (exact, slower) element by element.
#include <algorithm>
#include <cmath>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace stinr::cpu_ref {
namespace {

float one(const FmaPeakParams& p, float x) {
  float acc[kFmaChains];
  for (uint32_t k = 0; k < kFmaChains; ++k) acc[k] = x + float(k);
  for (uint32_t t = 0; t < p.iters; ++t)
    for (uint32_t k = 0; k < kFmaChains; ++k) acc[k] = std::fma(acc[k], p.a, p.b);
  float s = acc[0];
  for (uint32_t k = 1; k < kFmaChains; ++k) s = s + acc[k];
  return s;
}

#if defined(__x86_64__) && defined(__GNUC__)
// Elements i0 .. i0 + 15 with AVX2 FMA: lane l of vector h is element i0 + 8 h + l.
__attribute__((target("avx2,fma"))) void sixteen(const FmaPeakParams& p, const float* x, float* y) {
  const __m256 a = _mm256_set1_ps(p.a), b = _mm256_set1_ps(p.b);
  __m256 acc[2][kFmaChains];
  for (int h = 0; h < 2; ++h) {
    const __m256 xv = _mm256_loadu_ps(x + 8 * h);
    for (uint32_t k = 0; k < kFmaChains; ++k) acc[h][k] = _mm256_add_ps(xv, _mm256_set1_ps(float(k)));
  }
  for (uint32_t t = 0; t < p.iters; ++t)
    for (uint32_t k = 0; k < kFmaChains; ++k) {
      acc[0][k] = _mm256_fmadd_ps(acc[0][k], a, b);
      acc[1][k] = _mm256_fmadd_ps(acc[1][k], a, b);
    }
  for (int h = 0; h < 2; ++h) {
    __m256 s = acc[h][0];
    for (uint32_t k = 1; k < kFmaChains; ++k) s = _mm256_add_ps(s, acc[h][k]);
    _mm256_storeu_ps(y + 8 * h, s);
  }
}
// The same sixteen elements as one 16-lane AVX-512 vector per chain (8 independent chains; a
// core with two 512-bit FMA units needs them all): lane l is element i0 + l.
__attribute__((target("avx512f"))) void sixteen_avx512(const FmaPeakParams& p, const float* x, float* y) {
  const __m512 a = _mm512_set1_ps(p.a), b = _mm512_set1_ps(p.b), xv = _mm512_loadu_ps(x);
  __m512 acc[kFmaChains];
  for (uint32_t k = 0; k < kFmaChains; ++k) acc[k] = _mm512_add_ps(xv, _mm512_set1_ps(float(k)));
  for (uint32_t t = 0; t < p.iters; ++t)
    for (uint32_t k = 0; k < kFmaChains; ++k) acc[k] = _mm512_fmadd_ps(acc[k], a, b);
  __m512 s = acc[0];
  for (uint32_t k = 1; k < kFmaChains; ++k) s = _mm512_add_ps(s, acc[k]);
  _mm512_storeu_ps(y, s);
}
bool have_fma() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}
bool have_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
}
#endif

}  // namespace

void fma_peak(const FmaPeakParams& p, const float* x, float* y) {
  parallel_for((size_t(p.n) + 15) / 16, [&](size_t b0, size_t b1) {
    for (size_t b = b0; b < b1; ++b) {
      const size_t i0 = b * 16, m = std::min<size_t>(16, p.n - i0);
#if defined(__x86_64__) && defined(__GNUC__)
      if (m == 16 && (have_avx512() || have_fma())) {
        (have_avx512() ? sixteen_avx512 : sixteen)(p, x + i0, y + i0);
        continue;
      }
#endif
      for (size_t i = i0; i < i0 + m; ++i) y[i] = one(p, x[i]);
    }
  }, 64);
}

}  // namespace stinr::cpu_ref
