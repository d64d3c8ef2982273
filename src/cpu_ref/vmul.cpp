// Mirrors shaders/vmul.comp: y = w * y element by element, one rounded product.
#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void vmul(const VmulParams& p, const float* w, float* y) {
  parallel_for(p.n, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) y[i] = w[i] * y[i];
  }, 1 << 14);
}

}  // namespace stinr::cpu_ref
