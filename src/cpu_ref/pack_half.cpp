// Mirrors shaders/pack_half.comp: two floats to one word of halves, saturating at +-65504.
#include "core/threads.hpp"
#include "cpu_ref/half.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void pack_half(const PackHalfParams& p, const float* in, float* out) {
  const size_t pairs = p.n / 2;
  parallel_for(pairs, [&](size_t k0, size_t k1) { narrow_halves(in + 2 * k0, 2 * (k1 - k0), out, 2 * k0); }, 4096);
  if (p.n % 2) out[pairs] = pack2(in[p.n - 1], 0.f);  // the last word's high half: 0
}

}  // namespace stinr::cpu_ref
