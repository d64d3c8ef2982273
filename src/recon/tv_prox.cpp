#include "recon/tv_prox.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace stinr {

TvProx::TvProx(Backend& be, Shape shape, int iterations) : be_(be), s_(shape), iters_(iterations) {
  if (iterations < 1 || iterations > 100000) bad_input("TV prox: iterations must be 1..100000");
  const std::vector<float> zeros(2 * s_.count(), 0.f);
  d0_ = be_.alloc(zeros.size());
  d1_ = be_.alloc(zeros.size());
  be_.upload(*d0_, zeros.data());
  be_.upload(*d1_, zeros.data());
}

void TvProx::apply(const View& b, const View& x, float mu, bool nonneg) {
  if (!(mu >= 0) || !std::isfinite(mu)) bad_input("TV prox: mu must be finite and >= 0");
  const uint32_t planes = uint32_t(s_.frames * s_.channels), h = uint32_t(s_.height), w = uint32_t(s_.width);
  const uint32_t n2 = uint32_t(2 * s_.count());
  const FgpPrimalParams primal{planes, h, w, nonneg ? 1u : 0u, mu};
  if (mu == 0) {  // no TV: the dual stays zero and x = P_C(b)
    be_.axpby({n2, 0.f, 0.f}, *d0_, *d0_);
    be_.fgp_primal(primal, b, *d0_, x);
    return;
  }
  // Cold start: p_0 = r_1 = 0 (the buffers only ever hold finite values, so 0 * y = 0).
  Buffer* p_prev = d0_.get();
  Buffer* r = d1_.get();
  be_.axpby({n2, 0.f, 0.f}, *p_prev, *p_prev);
  be_.axpby({n2, 0.f, 0.f}, *r, *r);
  const FgpDualParams dual{planes, h, w, 1.f / (8.f * mu)};
  double t = 1;
  for (int k = 0; k < iters_; ++k) {
    be_.fgp_primal(primal, b, *r, x);  // x = P_C(b - mu L(r_k))
    be_.fgp_dual(dual, *r, x, *r);     // p_k = P_P(r_k + L^T(x) / (8 mu)), in place
    const double t_next = (1 + std::sqrt(1 + 4 * t * t)) / 2, beta = (t - 1) / t_next;
    // r_(k+1) = p_k + beta (p_k - p_(k-1)), written over p_(k-1); then the roles swap.
    be_.axpby({n2, float(1 + beta), float(-beta)}, *r, *p_prev);
    std::swap(p_prev, r);
    t = t_next;
  }
  be_.fgp_primal(primal, b, *p_prev, x);  // x = P_C(b - mu L(p_N))
}

}  // namespace stinr
