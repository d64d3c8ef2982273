// The gradient checks' shared difference quotient and the untrained network's layers, each
// against a fourth-order central difference (docs/kernels.md).
#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "check/gradient_common.hpp"
#include "core/rng.hpp"

namespace stinr::gradcheck {

double dot(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += double(a[i]) * b[i];
  return s;
}

// Compares `grad` with a fourth-order central difference of loss(v) over the coordinates
// `coords` of v (loss evaluated with v[i] replaced), step h.
GradientResult compare(const std::vector<float>& v, const std::vector<float>& grad, const std::vector<size_t>& coords,
                       double h, const std::function<double(const std::vector<float>&)>& loss) {
  double err = 0, mx = 0;
  std::vector<float> w = v;
  for (size_t i : coords) {
    auto at = [&](double d) {
      w[i] = float(double(v[i]) + d);
      const double l = loss(w);
      w[i] = v[i];
      return l;
    };
    const double num = (-at(2 * h) + 8 * at(h) - 8 * at(-h) + at(-2 * h)) / (12 * h);
    err = std::max(err, std::fabs(grad[i] - num));
    mx = std::max(mx, std::fabs(num));
  }
  GradientResult r;
  r.error = mx > 0 ? err / mx : err;
  return r;
}

std::vector<size_t> every(size_t n, size_t step) {
  std::vector<size_t> c;
  for (size_t i = 0; i < n; i += step) c.push_back(i);
  return c;
}

// A convolution: L(x, W) = <g, conv2d(x; W)>, linear in each coordinate, so the difference is
// exact up to rounding. Checks conv2d_backward_data (dL/dx: every input, the reflected border
// rows and columns included) and conv2d_backward_weights (dL/dW, dL/db).
std::vector<GradientResult> check_conv2d(Backend& be, const Conv2dParams& p, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> x(p.in_size()), w(p.weights()), g(p.out_size()), o(p.out_size()), dx(x.size()), dw(w.size());
  for (auto* v : {&x, &w, &g})
    for (auto& e : *v) e = rng.uniform(-1.f, 1.f);
  auto xb = be.alloc(x.size()), wb = be.alloc(w.size()), gb = be.alloc(g.size()), ob = be.alloc(o.size());
  auto db = be.alloc(x.size()), dwb = be.alloc(w.size());
  be.upload(*xb, x.data());
  be.upload(*wb, w.data());
  be.upload(*gb, g.data());
  be.conv2d_backward_data(p, *gb, *wb, *db);
  be.conv2d_backward_weights(p, *gb, *xb, *dwb);
  be.download(*db, dx.data());
  be.download(*dwb, dw.data());
  auto loss = [&](const std::vector<float>& xs, const std::vector<float>& ws) {
    be.upload(*xb, xs.data());
    be.upload(*wb, ws.data());
    be.conv2d(p, *xb, *wb, *ob);
    be.download(*ob, o.data());
    return dot(g, o);
  };
  GradientResult rd = compare(x, dx, every(x.size(), 1), std::ldexp(1.0, -6),
                              [&](const std::vector<float>& xs) { return loss(xs, w); });
  GradientResult rw = compare(w, dw, every(w.size(), 1), std::ldexp(1.0, -6),
                              [&](const std::vector<float>& ws) { return loss(x, ws); });
  rd.op = "conv2d_backward_data", rw.op = "conv2d_backward_weights";
  for (GradientResult* r : {&rd, &rw}) {
    r->variant = std::to_string(p.cin) + " -> " + std::to_string(p.cout) + ", " + std::to_string(p.h) + "x" + std::to_string(p.w) +
                 ", " + std::to_string(p.k) + "x" + std::to_string(p.k) + ", stride " + std::to_string(p.stride);
    r->backend = be.kind_name();
    r->tolerance = 1e-4;  // linear: only float rounding
    r->pass = std::isfinite(r->error) && r->error <= r->tolerance;
  }
  return {rd, rw};
}

// Batch normalisation: L(x, gamma, beta) = <g, batch_norm(x)>, nonlinear in x through the
// channel's mean and variance (the difference's truncation error is then O(h^4)). Checks
// batch_norm_backward's dL/dx (in place over dy) and its dL/dgamma, dL/dbeta.
std::vector<GradientResult> check_batch_norm(Backend& be, const BatchNormParams& p, uint64_t seed) {
  Rng rng(seed);
  const size_t n = p.size(), C = p.channels;
  std::vector<float> x(n), a(2 * C), g(n), y(n), dx(n), da(2 * C);
  for (auto* v : {&x, &a, &g})
    for (auto& e : *v) e = rng.uniform(-1.f, 1.f);
  auto xb = be.alloc(n), ab = be.alloc(2 * C), yb = be.alloc(n), sb = be.alloc(3 * C), gb = be.alloc(2 * C), db = be.alloc(n);
  be.upload(*xb, x.data());
  be.upload(*ab, a.data());
  be.upload(*db, g.data());
  be.batch_norm(p, *xb, *ab, *yb, *sb);
  be.batch_norm_backward(p, *xb, *sb, *gb, *db);
  be.download(*db, dx.data());
  be.download(*gb, da.data());
  auto loss = [&](const std::vector<float>& xs, const std::vector<float>& as) {
    be.upload(*xb, xs.data());
    be.upload(*ab, as.data());
    be.batch_norm(p, *xb, *ab, *yb, *sb);
    be.download(*yb, y.data());
    return dot(g, y);
  };
  GradientResult rd = compare(x, dx, every(n, 1), std::ldexp(1.0, -7), [&](const std::vector<float>& xs) { return loss(xs, a); });
  GradientResult ra = compare(a, da, every(2 * C, 1), std::ldexp(1.0, -7), [&](const std::vector<float>& as) { return loss(x, as); });
  rd.op = "batch_norm_backward (dx)", ra.op = "batch_norm_backward (dgamma, dbeta)";
  for (GradientResult* r : {&rd, &ra}) {
    r->variant = std::to_string(p.channels) + " channels of " + std::to_string(p.n);
    r->backend = be.kind_name();
    r->tolerance = 1e-3;  // float rounding of a sum of n terms over h
    r->pass = std::isfinite(r->error) && r->error <= r->tolerance;
  }
  return {rd, ra};
}

// A layer with no parameters: L(x) = <g, f(x)> against f's backward op, `n` inputs with
// |x| >= 0.125 (no stencil crosses leaky_relu's kink; f is linear in each coordinate then).
GradientResult check_layer(Backend& be, const std::string& op, const std::string& variant, size_t n, size_t m,
                           const std::function<void(const View& x, const View& y)>& f,
                           const std::function<void(const View& x, const View& g, const View& dx)>& df, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> x(n), g(m), y(m), dx(n);
  for (auto& v : x) v = (rng.uniform() < 0.5f ? -1.f : 1.f) * rng.uniform(0.125f, 1.f);
  for (auto& v : g) v = rng.uniform(-1.f, 1.f);
  auto xb = be.alloc(n), gb = be.alloc(m), yb = be.alloc(m), db = be.alloc(n);
  be.upload(*xb, x.data());
  be.upload(*gb, g.data());
  df(*xb, *gb, *db);
  be.download(*db, dx.data());
  GradientResult r = compare(x, dx, every(n, 1), std::ldexp(1.0, -6), [&](const std::vector<float>& xs) {
    be.upload(*xb, xs.data());
    f(*xb, *yb);
    be.download(*yb, y.data());
    return dot(g, y);
  });
  r.op = op, r.variant = variant, r.backend = be.kind_name();
  r.tolerance = 1e-4;
  r.pass = std::isfinite(r.error) && r.error <= r.tolerance;
  return r;
}

}  // namespace stinr::gradcheck
