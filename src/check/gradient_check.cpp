#include "check/gradient_check.hpp"

#include <algorithm>
#include <cmath>

#include "core/rng.hpp"

namespace stinr {
namespace {

GradientResult check_encode(Backend& be, const EncodeParams& p, double h, double tol, uint64_t seed) {
  const size_t np = size_t(p.n) * p.dims, nw = size_t(p.n) * p.width();
  Rng rng(seed);
  std::vector<float> x(np), g(nw), grad(np), enc(nw);
  // Coordinates on a grid of 2^-20 and steps of powers of two: x +- h, x +- 2h are exact floats,
  // so the difference quotient's spacing is exactly h.
  for (auto& v : x) v = std::ldexp(std::round(std::ldexp(rng.uniform(-1.f, 1.f), 20)), -20);
  for (auto& v : g) v = rng.uniform(-1.f, 1.f);
  auto xb = be.alloc(np), gb = be.alloc(nw), ob = be.alloc(nw), db = be.alloc(np);
  be.upload(*xb, x.data());
  be.upload(*gb, g.data());
  be.encode_backward(p, *xb, *gb, *db);
  be.download(*db, grad.data());
  // L(x) = <g, encode(x)>; each coordinate is moved on its own (they do not interact).
  auto loss_at = [&](size_t i, float xi) {
    std::vector<float> xs = x;
    xs[i] = xi;
    be.upload(*xb, xs.data());
    be.encode(p, *xb, *ob);
    be.download(*ob, enc.data());
    double s = 0;
    for (size_t j = 0; j < nw; ++j) s += double(g[j]) * enc[j];
    return s;
  };
  double err = 0, mx = 0;
  for (size_t i = 0; i < np; ++i) {
    // Fourth-order central difference.
    const float xi = x[i], hf = float(h);
    const double num = (-loss_at(i, xi + 2 * hf) + 8 * loss_at(i, xi + hf) - 8 * loss_at(i, xi - hf) +
                        loss_at(i, xi - 2 * hf)) / (12 * h);
    err = std::max(err, std::fabs(grad[i] - num));
    mx = std::max(mx, std::fabs(num));
  }
  GradientResult r;
  r.op = "encode_backward";
  r.variant = std::to_string(p.n) + " points x " + std::to_string(p.dims) + " dims, " + std::to_string(p.levels) + " levels";
  r.backend = be.kind_name();
  r.error = mx > 0 ? err / mx : err;
  r.tolerance = tol;
  r.pass = std::isfinite(r.error) && r.error <= tol;
  return r;
}

}  // namespace

std::vector<GradientResult> gradient_checks(Backend& be, uint64_t seed) {
  std::vector<GradientResult> out;
  // A fourth-order difference: truncation (h w)^4 / 30 relative to the gradient, rounding about
  // 2^-24 |L| / h. At 6 levels (w = 32 pi) with h = 2^-10: 3e-6 and 2e-5; at 10 levels
  // (w = 512 pi) with h = 2^-13: 2e-5 and 1e-5. At 16 levels (w = 32768 pi) with h = 2^-19:
  // 1e-5 and 1e-5.
  out.push_back(check_encode(be, {7, 1, 6}, std::ldexp(1.0, -10), 2e-4, seed));
  out.push_back(check_encode(be, {5, 2, 10}, std::ldexp(1.0, -13), 2e-4, seed + 1));
  out.push_back(check_encode(be, {3, 2, 16}, std::ldexp(1.0, -19), 2e-4, seed + 2));
  return out;
}

}  // namespace stinr
