#include "recon/tv_prox.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"

namespace stinr {

TvProx::TvProx(Backend& be, Shape shape, const TvProxConfig& cfg) : be_(be), s_(shape), cfg_(cfg) {
  if (cfg.iterations < 1 || cfg.iterations > 100000) bad_input("TV prox: iterations must be 1..100000");
  if (cfg.time && (!(cfg.time->weight >= 0) || !std::isfinite(cfg.time->weight)))
    bad_input("TV prox: the temporal weight must be finite and >= 0, got " + num(cfg.time->weight));
  comps_ = cfg.time ? 3 : 2;
  const std::vector<float> zeros(dual_size(), 0.f);
  d0_ = be_.alloc(zeros.size());
  d1_ = be_.alloc(zeros.size());
  be_.upload(*d0_, zeros.data());
  be_.upload(*d1_, zeros.data());
}

size_t TvProx::dual_size() const { return comps_ * s_.count(); }

std::vector<float> TvProx::dual() const {
  std::vector<float> d(dual_size());
  be_.download(kept_in_d0_ ? *d0_ : *d1_, d.data());
  return d;
}

void TvProx::set_dual(const std::vector<float>& d) {
  if (d.size() != dual_size()) bad_input("TV prox: a dual of " + std::to_string(d.size()) + " values, expected " + std::to_string(dual_size()));
  be_.upload(*d0_, d.data());
  kept_in_d0_ = true;
}

void TvProx::primal(const View& b, const View& dual, const View& x, float mu, bool nonneg) {
  const uint32_t h = uint32_t(s_.height), w = uint32_t(s_.width), nn = nonneg ? 1u : 0u;
  if (cfg_.time)
    be_.fgp_st_primal({uint32_t(s_.frames), uint32_t(s_.channels), h, w, nn, mu, cfg_.time->weight}, b, dual, x);
  else
    be_.fgp_primal({uint32_t(s_.frames * s_.channels), h, w, nn, mu}, b, dual, x);
}

void TvProx::dual_step(const View& in, const View& x, const View& out, float mu) {
  const uint32_t h = uint32_t(s_.height), w = uint32_t(s_.width);
  if (!cfg_.time) {  // 1 / (8 mu): the inverse of ||L||^2 <= 8 (Beck & Teboulle)
    be_.fgp_dual({uint32_t(s_.frames * s_.channels), h, w, 1.f / (8.f * mu)}, in, x, out);
    return;
  }
  const float m = cfg_.time->weight;
  FgpStDualParams d{uint32_t(s_.frames), uint32_t(s_.channels), h, w, kFgpIsotropic, 0, 0, m};
  if (cfg_.time->isotropic || m == 0) {
    // One step for the joint projection: ||L||^2 <= 4 + 4 + 4 mu_t^2.
    d.step = d.step_t = 1.f / ((8.f + 4.f * m * m) * mu);
    d.projection = cfg_.time->isotropic ? kFgpIsotropic : kFgpAnisotropicTime;
  } else {
    // The spatial and temporal blocks project apart, so each may take its own step (a
    // block-diagonal metric, in which the projection onto their product is still each
    // block's Euclidean one): half the joint bound each, 8 s + 4 mu_t^2 s_t = 1 / mu.
    d.projection = kFgpAnisotropicTime;
    d.step = 1.f / (16.f * mu);
    d.step_t = 1.f / (8.f * m * m * mu);
  }
  be_.fgp_st_dual(d, in, x, out);
}

void TvProx::apply(const View& b, const View& x, float mu, bool nonneg) {
  if (!(mu >= 0) || !std::isfinite(mu)) bad_input("TV prox: mu must be finite and >= 0");
  const uint32_t nd = uint32_t(dual_size());
  Buffer* p_prev = kept_in_d0_ ? d0_.get() : d1_.get();
  Buffer* r = kept_in_d0_ ? d1_.get() : d0_.get();
  if (mu == 0) {  // no TV: the dual stays zero and x = P_C(b)
    be_.axpby({nd, 0.f, 0.f}, *p_prev, *p_prev);
    primal(b, *p_prev, x, mu, nonneg);
    return;
  }
  if (cfg_.warm_start) {
    be_.axpby({nd, 1.f, 0.f}, *p_prev, *r);  // r_1 = p_0, the last apply's dual
  } else {
    // Cold start: p_0 = r_1 = 0 (the buffers only ever hold finite values, so 0 * y = 0).
    be_.axpby({nd, 0.f, 0.f}, *p_prev, *p_prev);
    be_.axpby({nd, 0.f, 0.f}, *r, *r);
  }
  double t = 1;
  for (int k = 0; k < cfg_.iterations; ++k) {
    primal(b, *r, x, mu, nonneg);  // x = P_C(b - mu L(r_k))
    dual_step(*r, x, *r, mu);      // p_k = P_P(r_k + step L^T(x)), in place
    const double t_next = (1 + std::sqrt(1 + 4 * t * t)) / 2, beta = (t - 1) / t_next;
    // r_(k+1) = p_k + beta (p_k - p_(k-1)), written over p_(k-1); then the roles swap.
    be_.axpby({nd, float(1 + beta), float(-beta)}, *r, *p_prev);
    std::swap(p_prev, r);
    t = t_next;
  }
  primal(b, *p_prev, x, mu, nonneg);  // x = P_C(b - mu L(p_N))
  kept_in_d0_ = p_prev == d0_.get();
}

}  // namespace stinr
