// Mirrors shaders/encode.comp and shaders/encode_backward.comp: the same sin/cos source
// (shaders/common/sincos_turns.glsl, included here as C++) and the same order of operations.
#include <cmath>

#include "core/threads.hpp"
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
inline float level_weight(float alpha, uint32_t k) {
  const float a = alpha - float(k);
  return a < 0.f ? 0.f : (a > 1.f ? 1.f : a);
}
}  // namespace

void encode(const EncodeParams& p, const float* in, float* out) {
  const size_t D = p.dims, W = p.row();
  parallel_for(size_t(p.n) * D, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) {
      const size_t pt = i / D, d = i % D;
      const float v = in[i];
      float* o = out + pt * W;
      o[d] = v;
      float half = 0.5f;  // 2^(k-1)
      for (uint32_t k = 0; k < p.levels; ++k, half *= 2.f) {
        float s, c;
        stinr_sincos_turns(v * half, s, c);
        const float w = level_weight(p.alpha, k);
        o[D + 2 * (k * D + d)] = w * s;
        o[D + 2 * (k * D + d) + 1] = w * c;
      }
    }
  }, 1024);
}

void encode_backward(const EncodeParams& p, const float* in, const float* grad_out, float* grad_in) {
  const size_t D = p.dims, W = p.row();
  parallel_for(size_t(p.n) * D, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) {
      const size_t pt = i / D, d = i % D;
      const float v = in[i];
      const float* g = grad_out + pt * W;
      float acc = g[d];
      float half = 0.5f, w = kPi;
      for (uint32_t k = 0; k < p.levels; ++k, half *= 2.f, w *= 2.f) {
        float s, c;
        stinr_sincos_turns(v * half, s, c);
        const float term = g[D + 2 * (k * D + d)] * c - g[D + 2 * (k * D + d) + 1] * s;
        const float wt = level_weight(p.alpha, k);
        acc = acc + w * (wt * term);
      }
      grad_in[i] = acc;
    }
  }, 1024);
}

}  // namespace stinr::cpu_ref
