#include "check/adjoint_check.hpp"

#include <cmath>
#include <vector>

#include "core/rng.hpp"

namespace stinr {
namespace {

std::vector<float> random_vec(size_t n, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> v(n);
  for (auto& x : v) x = rng.uniform(-1.f, 1.f);
  return v;
}
double dot(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += double(a[i]) * double(b[i]);
  return s;
}

}  // namespace

AdjointResult adjoint_check(LinearOperator& op, uint64_t seed, int trials, double tol) {
  Backend& be = op.backend();
  AdjointResult r;
  r.op = op.name();
  r.backend = be.kind_name();
  r.variant = op.domain().str() + " -> " + op.range().str();
  r.tolerance = tol;
  r.norm = operator_norm(op, seed);
  const size_t n = op.domain().count(), m = op.range().count();
  auto xb = be.alloc(n), yb = be.alloc(m), axb = be.alloc(m), atyb = be.alloc(n);
  for (int t = 0; t < trials; ++t) {
    const auto x = random_vec(n, seed + 17 * uint64_t(t) + 1), y = random_vec(m, seed + 17 * uint64_t(t) + 2);
    be.upload(*xb, x.data());
    be.upload(*yb, y.data());
    op.apply(*xb, *axb);
    op.adjoint(*yb, *atyb);
    std::vector<float> ax(m), aty(n);
    be.download(*axb, ax.data());
    be.download(*atyb, aty.data());
    const double denom = r.norm * std::sqrt(dot(x, x)) * std::sqrt(dot(y, y));
    const double err = std::fabs(dot(ax, y) - dot(x, aty)) / (denom > 0 ? denom : 1.0);
    r.error = std::max(r.error, std::isfinite(err) ? err : 1e300);
  }
  r.pass = r.error <= tol && std::isfinite(r.norm) && r.norm > 0;
  return r;
}

ParityResult operator_parity(const std::function<std::unique_ptr<LinearOperator>(Backend&)>& make,
                             Backend& test, Backend& ref, uint64_t seed, double bound) {
  auto a = make(test), b = make(ref);
  ParityResult r;
  r.op = a->name();
  r.backend = test.kind_name();
  r.variant = a->domain().str();
  r.bound = bound;
  const auto x = random_vec(a->domain().count(), seed), y = random_vec(a->range().count(), seed + 1);
  for (int pass = 0; pass < 2; ++pass) {
    const size_t nin = pass ? a->range().count() : a->domain().count();
    const size_t nout = pass ? a->domain().count() : a->range().count();
    const auto& in = pass ? y : x;
    std::vector<float> out_a(nout), out_b(nout);
    for (auto [op, be, out] : {std::tuple{a.get(), &test, &out_a}, std::tuple{b.get(), &ref, &out_b}}) {
      auto ib = be->alloc(nin), ob = be->alloc(nout);
      be->upload(*ib, in.data());
      if (pass) op->adjoint(*ib, *ob); else op->apply(*ib, *ob);
      be->download(*ob, out->data());
    }
    double err = 0, mx = 0;
    for (size_t i = 0; i < nout; ++i) {
      const double d = std::fabs(double(out_a[i]) - double(out_b[i]));
      err = std::max(err, std::isfinite(d) ? d : 1e300);
      mx = std::max(mx, std::fabs(double(out_b[i])));
    }
    r.max_rel_err = std::max(r.max_rel_err, mx > 0 ? err / mx : err);
  }
  r.pass = r.max_rel_err <= r.bound;
  return r;
}

}  // namespace stinr
