// Mirrors shaders/tv_grad.comp (TvGradParams, src/ops/op_params.hpp): g += weight * dTV/dx of the
// smoothed isotropic TV, each pixel's three terms in the shader's order. Parity: exact on the
// reference devices. Bindings: x, g.
#include <cmath>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void tv_grad(const TvGradParams& p, const float* x, float* g) {
  const size_t W = p.width, H = p.height, plane = W * H;
  // (dx + dy) / n, dx / n or dy / n at (i, j) of the plane at `o`.
  auto term = [&](size_t o, size_t i, size_t j, int which) {
    const float c = x[o + i * W + j];
    const float dx = j + 1 < W ? x[o + i * W + j + 1] - c : 0.f;
    const float dy = i + 1 < H ? x[o + (i + 1) * W + j] - c : 0.f;
    const float q = (dx * dx + dy * dy) + p.eps2;
    const float n = std::sqrt(q);
    return which == 0 ? (dx + dy) / n : which == 1 ? dx / n : dy / n;
  };
  parallel_for(plane * p.planes, [&](size_t e0, size_t e1) {
    for (size_t e = e0; e < e1; ++e) {
      const size_t o = (e / plane) * plane, r = e % plane, i = r / W, j = r % W;
      float d = -term(o, i, j, 0);
      if (j > 0) d = d + term(o, i, j - 1, 1);
      if (i > 0) d = d + term(o, i - 1, j, 2);
      g[e] = g[e] + p.weight * d;
    }
  }, 4096);
}

}  // namespace stinr::cpu_ref
