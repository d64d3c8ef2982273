// Mirrors shaders/fgp_primal.comp and shaders/fgp_dual.comp: the same operations per pixel, in
// the same order.
#include <cmath>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

namespace {
// One row of each pass: loops GCC vectorises, compiled once per instruction set (below) and
// picked by the MLP kernels' width. Sums, products, sqrt and division are correctly rounded in
// every lane, so every width gives the same bits.
#define STINR_FGP_ROWS(name, attr)                                                                                  \
  attr void primal_row_##name(const FgpPrimalParams& p, size_t i, const float* __restrict b, const float* P,       \
                              const float* Q, float* __restrict x) {                                              \
    for (size_t j = 0; j < p.w; ++j) {                                                                            \
      const size_t k = i * p.w + j;                                                                               \
      /* L(p, q): p and q here, minus p above and q to the left (absent terms are zero; p is */                  \
      /* zero on the last row and q on the last column by convention). */                                        \
      float l = (i + 1 < p.h ? P[k] : 0.f) + (j + 1 < p.w ? Q[k] : 0.f);                                           \
      if (i > 0) l = l - P[k - p.w];                                                                              \
      if (j > 0) l = l - Q[k - 1];                                                                                \
      float v = b[k] - p.lambda * l;                                                                              \
      if (p.nonneg != 0 && !(v > 0.f)) v = 0.f;                                                                   \
      x[k] = v;                                                                                                   \
    }                                                                                                             \
  }                                                                                                               \
  attr void dual_row_##name(const FgpDualParams& p, size_t i, size_t hw, const float* X, const float* R,           \
                            float* __restrict P) {                                                                \
    for (size_t j = 0; j < p.w; ++j) {                                                                            \
      const size_t k = i * p.w + j;                                                                               \
      const float gx = i + 1 < p.h ? X[k] - X[k + p.w] : 0.f; /* L^T(x), p part */                                 \
      const float gy = j + 1 < p.w ? X[k] - X[k + 1] : 0.f;   /* q part */                                        \
      const float a = i + 1 < p.h ? R[k] + p.step * gx : 0.f;                                                     \
      const float c = j + 1 < p.w ? R[hw + k] + p.step * gy : 0.f;                                                \
      const float n = std::sqrt(a * a + c * c);                                                                   \
      const float d = n > 1.f ? n : 1.f;                                                                          \
      P[k] = a / d;                                                                                               \
      P[hw + k] = c / d;                                                                                          \
    }                                                                                                             \
  }
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define STINR_FGP_WIDTHS(X) X(avx512, __attribute__((target("avx512f")))) X(avx2, __attribute__((target("avx2")))) X(base, )
#else
#define STINR_FGP_WIDTHS(X) X(base, )
#endif
STINR_FGP_WIDTHS(STINR_FGP_ROWS)
#undef STINR_FGP_ROWS
struct Rows {
  decltype(&primal_row_base) primal;
  decltype(&dual_row_base) dual;
};
Rows rows() {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  const int lanes = vector_lanes();
  if (lanes >= 16) return {&primal_row_avx512, &dual_row_avx512};
  if (lanes >= 8) return {&primal_row_avx2, &dual_row_avx2};
#endif
  return {&primal_row_base, &dual_row_base};
}
}  // namespace

void fgp_primal(const FgpPrimalParams& p, const float* b, const float* dual, float* x) {
  const size_t hw = size_t(p.h) * p.w;
  const auto row = rows().primal;
  parallel_for(size_t(p.planes) * p.h, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.h, i = r % p.h;
      const float* P = dual + 2 * plane * hw;
      row(p, i, b + plane * hw, P, P + hw, x + plane * hw);
    }
  }, 8);
}

void fgp_dual(const FgpDualParams& p, const float* dual_in, const float* x, float* dual_out) {
  const size_t hw = size_t(p.h) * p.w;
  const auto row = rows().dual;
  parallel_for(size_t(p.planes) * p.h, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.h, i = r % p.h;
      row(p, i, hw, x + plane * hw, dual_in + 2 * plane * hw, dual_out + 2 * plane * hw);
    }
  }, 8);
}

}  // namespace stinr::cpu_ref
