// Mirrors shaders/motion_tv_grad.comp (MotionTvGradParams, src/ops/op_params.hpp): g += weight *
// dTVt/dx of the smoothed TV in time of the warped points, each point's two terms in the
// shader's order. Parity: exact on the reference devices. Bindings: x, g.
#include <cmath>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void motion_tv_grad(const MotionTvGradParams& p, const float* x, float* g) {
  const size_t P = p.points, F = p.frames;
  parallel_for(P * F, [&](size_t e0, size_t e1) {
    for (size_t e = e0; e < e1; ++e) {
      const size_t f = e / P, i = e % P;
      float dx = 0.f, dy = 0.f;
      // a / n of the pair (f0, f0 + 1) at point i, both components.
      auto pair = [&](size_t f0, float& tx, float& ty) {
        const float* u = x + 2 * (f0 * P + i);
        const float* v = x + 2 * ((f0 + 1) * P + i);
        const float ax = v[0] - u[0], ay = v[1] - u[1];
        const float q = (ax * ax + ay * ay) + p.eps2;
        const float n = std::sqrt(q);
        tx = ax / n, ty = ay / n;
      };
      float tx, ty;
      if (f > 0) pair(f - 1, tx, ty), dx = dx + tx, dy = dy + ty;
      if (f + 1 < F) pair(f, tx, ty), dx = dx - tx, dy = dy - ty;
      g[2 * e] = g[2 * e] + p.weight * dx;
      g[2 * e + 1] = g[2 * e + 1] + p.weight * dy;
    }
  }, 4096);
}

}  // namespace stinr::cpu_ref
