// Mirrors shaders/cmul.comp: (sr + i si)(kr + i ki) with ki negated for the conjugate, as
// re = sr*kr - si*ki, im = sr*ki + si*kr, each product rounded separately.
#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void cmul(const CmulParams& p, float* spec, const float* kernel) {
  const size_t n = p.plane_complex();
  const float sign = p.conjugate ? -1.f : 1.f;
  parallel_for(p.planes, [&](size_t p0, size_t p1) {
    for (size_t plane = p0; plane < p1; ++plane) {
      float* s = spec + 2 * plane * n;
      const float* k = kernel + 2 * (plane % p.kernel_planes) * n;
      for (size_t i = 0; i < n; ++i) {
        const float sr = s[2 * i], si = s[2 * i + 1];
        const float kr = k[2 * i], ki = sign * k[2 * i + 1];
        s[2 * i] = sr * kr - si * ki;
        s[2 * i + 1] = sr * ki + si * kr;
      }
    }
  });
}

}  // namespace stinr::cpu_ref
