// Mirrors shaders/fgp_primal.comp and shaders/fgp_dual.comp: the same operations per pixel, in
// the same order.
#include <algorithm>
#include <cmath>

#include "core/threads.hpp"
#include "cpu_ref/clones.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

namespace {
constexpr size_t kFgpChunk = 256;
// One row of each pass: vector loops (cpu_ref/clones.hpp; fgp.cpp is compiled without errno
// for sqrt). Sums, products, sqrt and division are correctly rounded in every lane.
STINR_VECTOR_CLONES void primal_row(const FgpPrimalParams& p, size_t i, const float* b, const float* P, const float* Q,
                                    float* x) {
  // The parameters in locals: a float store could alias them, which would keep the loop scalar.
  const size_t w = p.w, h = p.h;
  const float lambda = p.lambda;
  const bool nonneg = p.nonneg != 0;
  for (size_t j = 0; j < w; ++j) {
    const size_t k = i * w + j;
    // L(p, q): p and q here, minus p above and q to the left (absent terms are zero; p is
    // zero on the last row and q on the last column by convention).
    float l = (i + 1 < h ? P[k] : 0.f) + (j + 1 < w ? Q[k] : 0.f);
    if (i > 0) l = l - P[k - w];
    if (j > 0) l = l - Q[k - 1];
    float v = b[k] - lambda * l;
    if (nonneg && !(v > 0.f)) v = 0.f;
    x[k] = v;
  }
}
// R may be P (the dual step runs in place): each chunk of R is copied first, so the loop
// that writes P reads only the copy and x, and vectorises.
STINR_VECTOR_CLONES void dual_row(const FgpDualParams& p, size_t i, size_t hw, const float* X, const float* R,
                                  float* P) {
  const size_t w = p.w, h = p.h;  // in locals, as above
  const float step = p.step;
  float r0[kFgpChunk], r1[kFgpChunk];
  for (size_t j0 = 0; j0 < w; j0 += kFgpChunk) {
    const size_t m = std::min(kFgpChunk, w - j0), k0 = i * w + j0;
    std::copy(R + k0, R + k0 + m, r0);
    std::copy(R + hw + k0, R + hw + k0 + m, r1);
    for (size_t t = 0; t < m; ++t) {
      const size_t j = j0 + t, k = k0 + t;
      const float gx = i + 1 < h ? X[k] - X[k + w] : 0.f;  // L^T(x), p part
      const float gy = j + 1 < w ? X[k] - X[k + 1] : 0.f;  // q part
      const float a = i + 1 < h ? r0[t] + step * gx : 0.f;
      const float c = j + 1 < w ? r1[t] + step * gy : 0.f;
      const float n = std::sqrt(a * a + c * c);
      const float d = n > 1.f ? n : 1.f;
      P[k] = a / d;
      P[hw + k] = c / d;
    }
  }
}
}  // namespace

void fgp_primal(const FgpPrimalParams& p, const float* b, const float* dual, float* x) {
  const size_t hw = size_t(p.h) * p.w;
  parallel_for(size_t(p.planes) * p.h, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.h, i = r % p.h;
      const float* P = dual + 2 * plane * hw;
      primal_row(p, i, b + plane * hw, P, P + hw, x + plane * hw);
    }
  }, 8);
}

void fgp_dual(const FgpDualParams& p, const float* dual_in, const float* x, float* dual_out) {
  const size_t hw = size_t(p.h) * p.w;
  parallel_for(size_t(p.planes) * p.h, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.h, i = r % p.h;
      dual_row(p, i, hw, x + plane * hw, dual_in + 2 * plane * hw, dual_out + 2 * plane * hw);
    }
  }, 8);
}

}  // namespace stinr::cpu_ref
