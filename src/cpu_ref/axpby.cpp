// Mirrors shaders/axpby.comp: y = a*x + b*y, two rounded products and one rounded sum.
#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void axpby(const AxpbyParams& p, const float* x, float* y) {
  const float a = p.a, b = p.b;
  parallel_for(p.n, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) y[i] = a * x[i] + b * y[i];
  }, 1 << 14);
}

}  // namespace stinr::cpu_ref
