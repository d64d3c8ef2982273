// Mirrors shaders/sum_partials.comp: each output folds its partial sums in ascending order,
// every sum rounded on its own.
#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void sum_partials(const SumPartialsParams& p, const float* parts, float* out) {
  const size_t n = p.n;
  parallel_for(n, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) {
      float s = p.accumulate ? out[i] : parts[i];
      for (size_t k = p.accumulate ? 0 : 1; k < p.parts; ++k) s = s + parts[k * n + i];
      out[i] = s;
    }
  }, 4096);
}

}  // namespace stinr::cpu_ref
