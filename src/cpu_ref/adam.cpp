// Mirrors shaders/adam.comp (AdamParams): the same operations per parameter, in the same order.
#include <cmath>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void adam(const AdamParams& p, const float* grad, float* param, float* m, float* v) {
  const float omb1 = 1.f - p.b1, omb2 = 1.f - p.b2;
  parallel_for(p.n, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) {
      const float g = grad[i];
      const float mi = p.b1 * m[i] + omb1 * g;
      const float vi = p.b2 * v[i] + omb2 * (g * g);
      const float den = std::sqrt(vi * p.c2) + p.eps;
      param[i] = param[i] - p.lr * ((mi * p.c1) / den);
      m[i] = mi;
      v[i] = vi;
    }
  }, 1 << 14);
}

}  // namespace stinr::cpu_ref
