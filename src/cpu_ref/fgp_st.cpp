// Mirrors shaders/fgp_st_primal.comp and shaders/fgp_st_dual.comp: the same operations per
// pixel, in the same order (FgpStPrimalParams, FgpStDualParams in ops/op_params.hpp).
#include <algorithm>
#include <cmath>

#include "core/threads.hpp"
#include "cpu_ref/clones.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

namespace {
constexpr size_t kChunk = 256;

// One row of the primal half. P, Q, R: this plane's dual planes; Rp: the previous frame's r
// plane of the same channel (kFirst: none). The frame's place is a template parameter, so that
// the loop has no branch on it and vectorises; every lane does the shader's operations in order.
template <bool kFirst, bool kLast>
STINR_VECTOR_CLONES void st_primal_row(const FgpStPrimalParams& p, size_t i, const float* b, const float* P, const float* Q,
                                       const float* R, const float* Rp, float* x) {
  const size_t w = p.w, h = p.h;  // in locals: a float store could alias the parameters
  const float lambda = p.lambda, mu = p.mu_t;
  const bool nonneg = p.nonneg != 0;
  for (size_t j = 0; j < w; ++j) {
    const size_t k = i * w + j;
    float ls = (i + 1 < h ? P[k] : 0.f) + (j + 1 < w ? Q[k] : 0.f);
    if (i > 0) ls = ls - P[k - w];
    if (j > 0) ls = ls - Q[k - 1];
    float lt = !kLast ? R[k] : 0.f;
    if (!kFirst) lt = lt - Rp[k];
    const float l = ls + mu * lt;
    float v = b[k] - lambda * l;
    if (nonneg && !(v > 0.f)) v = 0.f;
    x[k] = v;
  }
}

// One row of the dual half, in place as fgp_dual's: each chunk of the input's three components
// is copied first. X: this plane; Xn: the next frame's plane of the same channel (kLast: none).
// The projection and the frame's place are template parameters (branch-free loops).
template <uint32_t kProj, bool kLast>
STINR_VECTOR_CLONES void st_dual_row(const FgpStDualParams& p, size_t i, size_t hw, const float* X, const float* Xn,
                                     const float* Din, float* Dout) {
  const size_t w = p.w, h = p.h;
  const float step = p.step, step_t = p.step_t, mu = p.mu_t;
  float r0[kChunk], r1[kChunk], r2[kChunk];
  for (size_t j0 = 0; j0 < w; j0 += kChunk) {
    const size_t m = std::min(kChunk, w - j0), k0 = i * w + j0;
    std::copy(Din + k0, Din + k0 + m, r0);
    std::copy(Din + hw + k0, Din + hw + k0 + m, r1);
    std::copy(Din + 2 * hw + k0, Din + 2 * hw + k0 + m, r2);
    for (size_t t = 0; t < m; ++t) {
      const size_t j = j0 + t, k = k0 + t;
      const float gx = i + 1 < h ? X[k] - X[k + w] : 0.f;
      const float gy = j + 1 < w ? X[k] - X[k + 1] : 0.f;
      const float gt = !kLast ? X[k] - Xn[k] : 0.f;
      const float a = i + 1 < h ? r0[t] + step * gx : 0.f;
      const float c = j + 1 < w ? r1[t] + step * gy : 0.f;
      const float e = !kLast ? r2[t] + step_t * (mu * gt) : 0.f;
      float pa = a, pc = c, pe = e;
      if constexpr (kProj == kFgpIsotropic) {
        const float n = std::sqrt(a * a + c * c + e * e);
        const float d = n > 1.f ? n : 1.f;
        pa = a / d, pc = c / d, pe = e / d;
      } else if constexpr (kProj == kFgpAnisotropicTime) {
        const float n = std::sqrt(a * a + c * c);
        const float d = n > 1.f ? n : 1.f;
        pa = a / d, pc = c / d;
        pe = e > 1.f ? 1.f : e < -1.f ? -1.f : e;
      }
      Dout[k] = pa;
      Dout[hw + k] = pc;
      Dout[2 * hw + k] = pe;
    }
  }
}

template <uint32_t kProj>
void st_dual_row_at(const FgpStDualParams& p, size_t i, size_t hw, const float* X, const float* Xn, const float* Din, float* Dout) {
  if (Xn) st_dual_row<kProj, false>(p, i, hw, X, Xn, Din, Dout);
  else st_dual_row<kProj, true>(p, i, hw, X, Xn, Din, Dout);
}
}  // namespace

void fgp_st_primal(const FgpStPrimalParams& p, const float* b, const float* dual, float* x) {
  const size_t hw = size_t(p.h) * p.w, C = p.channels;
  parallel_for(size_t(p.planes()) * p.h, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.h, i = r % p.h, f = plane / C;
      const float* D = dual + 3 * plane * hw;
      const float* Rp = f > 0 ? dual + 3 * (plane - C) * hw + 2 * hw : nullptr;
      const bool first = f == 0, last = f + 1 == p.frames;
      auto* row = first ? (last ? &st_primal_row<true, true> : &st_primal_row<true, false>)
                        : (last ? &st_primal_row<false, true> : &st_primal_row<false, false>);
      row(p, i, b + plane * hw, D, D + hw, D + 2 * hw, Rp, x + plane * hw);
    }
  }, 8);
}

void fgp_st_dual(const FgpStDualParams& p, const float* dual_in, const float* x, float* dual_out) {
  const size_t hw = size_t(p.h) * p.w, C = p.channels;
  auto* row = p.projection == kFgpIsotropic         ? &st_dual_row_at<kFgpIsotropic>
              : p.projection == kFgpAnisotropicTime ? &st_dual_row_at<kFgpAnisotropicTime>
                                                    : &st_dual_row_at<kFgpNoProjection>;
  parallel_for(size_t(p.planes()) * p.h, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.h, i = r % p.h, f = plane / C;
      const float* Xn = f + 1 < p.frames ? x + (plane + C) * hw : nullptr;
      row(p, i, hw, x + plane * hw, Xn, dual_in + 3 * plane * hw, dual_out + 3 * plane * hw);
    }
  }, 8);
}

}  // namespace stinr::cpu_ref
