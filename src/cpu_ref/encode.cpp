// Mirrors shaders/encode.comp and shaders/encode_backward.comp: the same sin/cos source
// (shaders/common/sincos_turns.glsl, included here as C++) and the same order of operations.
#include <algorithm>
#include <cmath>

#include "core/threads.hpp"
#include "cpu_ref/clones.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {
namespace {
using std::floor;
#define STINR_PRECISE
#define STINR_OUT(T) T&
#include "common/sincos_turns.glsl"
#undef STINR_OUT
#undef STINR_PRECISE
constexpr float kPi = 3.14159265358979f;
// sin and cos of 2 pi u[j] for n values: one vector loop (cpu_ref/clones.hpp; this file is
// compiled with -fno-trapping-math for the vector floor), the same operations in every lane.
STINR_VECTOR_CLONES void sincos_many(const float* __restrict u, size_t n, float* __restrict s, float* __restrict c) {
  for (size_t j = 0; j < n; ++j) {
    float a, b;
    stinr_sincos_turns(u[j], a, b);
    s[j] = a, c[j] = b;
  }
}
// Values a chunk: the block the sines are computed in before they are written out.
constexpr size_t kChunk = 256;

inline float level_weight(float alpha, uint32_t k) {
  const float a = alpha - float(k);
  return a < 0.f ? 0.f : (a > 1.f ? 1.f : a);
}
}  // namespace

void encode(const EncodeParams& p, const float* in, float* out) {
  const size_t D = p.dims, W = p.row(), L = p.levels;
  parallel_for((size_t(p.n) * D + kChunk - 1) / kChunk, [&](size_t c0, size_t c1) {
    float u[kChunk], s[kChunk], c[kChunk];
    for (size_t ch = c0; ch < c1; ++ch) {
      const size_t i0 = ch * kChunk, m = std::min(kChunk, size_t(p.n) * D - i0);
      for (size_t j = 0; j < m; ++j) {
        const size_t i = i0 + j;
        out[(i / D) * W + i % D] = in[i];
      }
      float half = 0.5f;  // 2^(k-1)
      for (size_t k = 0; k < L; ++k, half *= 2.f) {
        for (size_t j = 0; j < m; ++j) u[j] = in[i0 + j] * half;
        sincos_many(u, m, s, c);
        const float w = level_weight(p.alpha, uint32_t(k));
        for (size_t j = 0; j < m; ++j) {
          const size_t i = i0 + j;
          float* o = out + (i / D) * W + D + 2 * (k * D + i % D);
          o[0] = w * s[j];
          o[1] = w * c[j];
        }
      }
    }
  }, 4);
}

void encode_backward(const EncodeParams& p, const float* in, const float* grad_out, float* grad_in) {
  const size_t D = p.dims, W = p.row(), L = p.levels;
  parallel_for((size_t(p.n) * D + kChunk - 1) / kChunk, [&](size_t c0, size_t c1) {
    float u[kChunk], s[kChunk], c[kChunk], acc[kChunk];
    for (size_t ch = c0; ch < c1; ++ch) {
      const size_t i0 = ch * kChunk, m = std::min(kChunk, size_t(p.n) * D - i0);
      for (size_t j = 0; j < m; ++j) {
        const size_t i = i0 + j;
        acc[j] = grad_out[(i / D) * W + i % D];
      }
      float half = 0.5f, w = kPi;
      for (size_t k = 0; k < L; ++k, half *= 2.f, w *= 2.f) {
        for (size_t j = 0; j < m; ++j) u[j] = in[i0 + j] * half;
        sincos_many(u, m, s, c);
        const float wt = level_weight(p.alpha, uint32_t(k));
        for (size_t j = 0; j < m; ++j) {
          const size_t i = i0 + j;
          const float* g = grad_out + (i / D) * W + D + 2 * (k * D + i % D);
          const float term = g[0] * c[j] - g[1] * s[j];
          acc[j] = acc[j] + w * (wt * term);
        }
      }
      std::copy(acc, acc + m, grad_in + i0);
    }
  }, 4);
}

}  // namespace stinr::cpu_ref
