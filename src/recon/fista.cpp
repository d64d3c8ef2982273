#include "recon/fista.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include "recon/operator.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

namespace stinr {

Fista::Fista(LinearOperator& A, const View& y, const FistaConfig& cfg)
    : A_(A), be_(A.backend()), y_(y), cfg_(cfg) {
  if (!(cfg.weight >= 0) || !std::isfinite(cfg.weight)) bad_input("FISTA: the regularisation weight must be >= 0");
  if (cfg.iterations < 0) bad_input("FISTA: iterations must be >= 0");
  if (!(cfg.step_scale > 0) || !std::isfinite(cfg.step_scale)) bad_input("FISTA: the step scale must be finite and > 0");
  const size_t n = A.domain().count(), m = A.range().count();
  if (y.count != m) bad_input("FISTA: the measurement does not match the operator's range");
  // ||A||^2 from power iteration, with 2% headroom for its estimate being slightly low.
  const double norm = operator_norm(A, cfg.seed, 50);
  if (!(norm > 0)) bad_input("FISTA: the operator is zero (an all-zero PSF?)");
  L_ = 1.02 * norm * norm;
  x_ = be_.alloc(n);
  x_prev_ = be_.alloc(n);
  z_ = be_.alloc(n);
  g_ = be_.alloc(n);
  r_ = be_.alloc(m);
  const std::vector<float> zeros(n, 0.f);
  for (Buffer* b : {x_.get(), x_prev_.get(), z_.get()}) be_.upload(*b, zeros.data());
  if (cfg.time && cfg.reg != FistaConfig::Reg::TvNonneg) bad_input("FISTA: a temporal term needs the TV prior");
  if (cfg.reg == FistaConfig::Reg::TvNonneg)
    prox_ = std::make_unique<TvProx>(be_, A.domain(), TvProxConfig{cfg.prox_iterations, cfg.time, cfg.prox_warm_start});
}

void Fista::step() {
  const uint32_t n = uint32_t(A_.domain().count()), m = uint32_t(A_.range().count());
  const float tau = float(cfg_.step_scale / L_);
  // Gradient of the data term at z: g = A^T (A z - y).
  A_.apply(*z_, *r_);
  be_.axpby({m, -1.f, 1.f}, y_, *r_);  // r = A z - y
  A_.adjoint(*r_, *g_);
  // x_prev <- x (keep x_k), then the forward step into g: g = z - tau g.
  std::swap(x_, x_prev_);
  be_.axpby({n, 1.f, -tau}, *z_, *g_);
  // Backward (prox) step: x_(k+1) = prox_(tau R)(g).
  if (prox_) {
    prox_->apply(*g_, *x_, tau * cfg_.weight, true);
  } else {
    // prox of tau * w/2 ||x||^2 is x / (1 + tau w). (b = 0 discards x's old, finite, values.)
    be_.axpby({n, float(1.0 / (1.0 + double(tau) * cfg_.weight)), 0.f}, *g_, *x_);
  }
  // Momentum: z = x_(k+1) + beta (x_(k+1) - x_k), beta = (t_k - 1) / t_(k+1).
  const double t_next = (1 + std::sqrt(1 + 4 * t_ * t_)) / 2, beta = (t_ - 1) / t_next;
  be_.axpby({n, float(1 + beta), 0.f}, *x_, *z_);
  be_.axpby({n, float(-beta), 1.f}, *x_prev_, *z_);
  t_ = t_next;
  ++k_;
}

FistaState Fista::state() const {
  FistaState s;
  const size_t n = A_.domain().count();
  for (auto [buf, out] : {std::pair{x_.get(), &s.x}, std::pair{x_prev_.get(), &s.x_prev}, std::pair{z_.get(), &s.z}}) {
    out->resize(n);
    be_.download(*buf, out->data());
  }
  if (prox_ && cfg_.prox_warm_start) s.dual = prox_->dual();
  s.t = t_, s.k = k_, s.step_scale = cfg_.step_scale;
  return s;
}

void Fista::restore(const FistaState& s) {
  const size_t n = A_.domain().count();
  const bool warm = prox_ && cfg_.prox_warm_start;
  if (s.x.size() != n || s.x_prev.size() != n || s.z.size() != n || (warm && s.dual.size() != prox_->dual_size()) ||
      (!warm && !s.dual.empty()))
    bad_input("FISTA: the state does not fit this problem");
  if (warm) prox_->set_dual(s.dual);
  be_.upload(*x_, s.x.data());
  be_.upload(*x_prev_, s.x_prev.data());
  be_.upload(*z_, s.z.data());
  t_ = s.t, k_ = s.k;
  set_step_scale(s.step_scale);
}

void Fista::set_step_scale(float s) {
  if (!(s > 0) || !std::isfinite(s)) bad_input("FISTA: the step scale must be finite and > 0, got " + num(s));
  cfg_.step_scale = s;
}

double Fista::data_residual() {
  const size_t m = A_.range().count();
  A_.apply(*x_, *r_);
  be_.axpby({uint32_t(m), -1.f, 1.f}, y_, *r_);
  std::vector<float> r(m);
  be_.download(*r_, r.data());
  double s = 0;
  for (float v : r) s += double(v) * v;
  return 0.5 * s;
}

}  // namespace stinr
