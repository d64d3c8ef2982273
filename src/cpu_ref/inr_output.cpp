// Mirrors shaders/inr_output.comp and shaders/inr_output_backward.comp (InrOutputParams).
#include <cmath>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void inr_output(const InrOutputParams& p, const float* z, float* img) {
  const size_t C = p.channels;
  parallel_for(size_t(p.n) * C, [&](size_t e0, size_t e1) {
    for (size_t e = e0; e < e1; ++e) {  // e = c * n + k, the planar image index
      const size_t c = e / p.n, k = e % p.n;
      const float x = z[k * C + c];
      float s;
      if (p.kind == 1) {
        s = x > 0.f ? x : 0.f;
      } else {
        const float r = std::sqrt(1.f + x * x);
        s = p.kind == 2 ? 0.5f * (x + r) : 0.5f + 0.5f * (x / r);
      }
      img[e] = p.scale * s;
    }
  }, 4096);
}

void inr_output_backward(const InrOutputParams& p, const float* z, const float* dimg, float* dz) {
  const size_t C = p.channels;
  parallel_for(size_t(p.n) * C, [&](size_t e0, size_t e1) {
    for (size_t e = e0; e < e1; ++e) {  // e = k * C + c, the point-major z index
      const size_t k = e / C, c = e % C;
      const float x = z[e];
      float d;
      if (p.kind == 1) {
        d = x > 0.f ? p.scale : 0.f;
      } else {
        const float q = 1.f + x * x;
        const float r = std::sqrt(q);
        d = p.kind == 2 ? (0.5f * p.scale) * (1.f + x / r) : (0.5f * p.scale) / (q * r);
      }
      dz[e] = dimg[c * p.n + k] * d;
    }
  }, 4096);
}

}  // namespace stinr::cpu_ref
