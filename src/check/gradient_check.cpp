#include "check/gradient_check.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "check/gradient_common.hpp"
#include "core/rng.hpp"

namespace stinr {
namespace {

using gradcheck::compare;
using gradcheck::dot;
using gradcheck::every;
using gradcheck::check_conv2d;
using gradcheck::check_batch_norm;
using gradcheck::check_layer;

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
  r.variant = std::to_string(p.n) + " points x " + std::to_string(p.dims) + " dims, " + std::to_string(p.levels) + " levels" +
              (p.alpha < float(p.levels) ? ", alpha " + std::to_string(p.alpha).substr(0, 4) : "");
  r.backend = be.kind_name();
  r.error = mx > 0 ? err / mx : err;
  r.tolerance = tol;
  r.pass = std::isfinite(r.error) && r.error <= tol;
  return r;
}




// One layer: L(in, W) = <g, layer(relu(in); W)>, relu applied to the input on the host
// (the ReLU of the layer below, whose mask mlp_backward_data applies). The inputs keep
// |in| >= 0.125 so no step crosses the kink; L is then linear in each coordinate and the
// difference exact up to rounding. Checks mlp_backward_data (dL/din) and
// mlp_backward_weights (dL/dW, dL/db).
std::vector<GradientResult> check_mlp(Backend& be, uint32_t n, uint32_t in, uint32_t out, uint64_t seed) {
  const MlpParams p{n, in, out, in, out, 0};
  Rng rng(seed);
  std::vector<float> x(size_t(n) * in), w(p.weights()), g(size_t(n) * out);
  for (auto& v : x) v = (rng.uniform() < 0.5f ? -1.f : 1.f) * rng.uniform(0.125f, 1.f);
  for (auto& v : w) v = rng.uniform(-1.f, 1.f);
  for (auto& v : g) v = rng.uniform(-1.f, 1.f);
  auto xb = be.alloc(x.size()), rb = be.alloc(x.size()), wb = be.alloc(w.size()), gb = be.alloc(g.size());
  auto ob = be.alloc(g.size()), db = be.alloc(x.size()), dwb = be.alloc(w.size());
  std::vector<float> relu_x(x.size()), o(g.size()), dx(x.size()), dw(w.size());
  auto relu = [](const std::vector<float>& a) {
    std::vector<float> r(a);
    for (auto& v : r) v = v > 0.f ? v : 0.f;
    return r;
  };
  relu_x = relu(x);
  be.upload(*xb, x.data());
  be.upload(*rb, relu_x.data());
  be.upload(*wb, w.data());
  be.upload(*gb, g.data());
  MlpParams bd = p;
  bd.relu = 1;  // mask by the input activation: relu(x) > 0 exactly where x > 0
  be.mlp_backward_data(bd, *gb, *wb, *rb, *db);
  be.mlp_backward_weights({n, in, out, in, out, 0}, *gb, *rb, *dwb);
  be.download(*db, dx.data());
  be.download(*dwb, dw.data());
  auto loss = [&](const std::vector<float>& xs, const std::vector<float>& ws) {
    const std::vector<float> rx = relu(xs);
    be.upload(*rb, rx.data());
    be.upload(*wb, ws.data());
    be.mlp_forward(p, *rb, *wb, *ob);
    be.download(*ob, o.data());
    return dot(g, o);
  };
  const std::string v = std::to_string(n) + " x " + std::to_string(in) + " -> " + std::to_string(out);
  GradientResult rd = compare(x, dx, every(x.size(), 1), std::ldexp(1.0, -6),
                              [&](const std::vector<float>& xs) { return loss(xs, w); });
  GradientResult rw = compare(w, dw, every(w.size(), 3), std::ldexp(1.0, -6),
                              [&](const std::vector<float>& ws) { return loss(x, ws); });
  rd.op = "mlp_backward_data", rw.op = "mlp_backward_weights";
  for (GradientResult* r : {&rd, &rw}) {
    r->variant = v;
    r->backend = be.kind_name();
    r->tolerance = 1e-4;  // linear: only float rounding, ~2^-24 |L| / h
    r->pass = std::isfinite(r->error) && r->error <= r->tolerance;
  }
  return {rd, rw};
}




// A whole MLP: L(x) = <g, mlp(x)>, through mlp_fused_forward; its gradient from
// mlp_fused_backward's din (which chains through every layer's deltas). A ReLU network is
// linear between kinks, so a stencil whose points all share the base point's ReLU pattern
// differs only by rounding; a coordinate whose stencil crosses a kink is skipped (none at the
// seeds used, but a future change of seed must not turn a kink into a false failure).
GradientResult check_mlp_fused(Backend& be, const MlpFusedParams& p, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> x(size_t(p.n) * p.in_dim), w(p.weights()), g(size_t(p.n) * p.out_dim);
  for (auto& v : x) v = rng.uniform(-1.f, 1.f);
  for (uint32_t l = 0; l <= p.depth; ++l) {
    const float a = std::sqrt(6.f / float(p.layer_in(l)));
    for (size_t i = 0; i < p.layer_weights(l); ++i) w[p.weight_offset(l) + i] = rng.uniform(-a, a);
  }
  for (auto& v : g) v = rng.uniform(-1.f, 1.f);
  auto xb = be.alloc(x.size()), wb = be.alloc(w.size()), ab = be.alloc(p.acts()), db = be.alloc(p.acts());
  auto dxb = be.alloc(x.size());
  be.upload(*wb, w.data());
  std::vector<float> acts(p.acts()), dx(x.size());
  const size_t top = p.act_offset(p.depth);
  auto run = [&](const std::vector<float>& xs, std::vector<bool>* pattern) {
    be.upload(*xb, xs.data());
    be.mlp_fused_forward(p, *xb, *wb, *ab);
    be.download(*ab, acts.data());
    if (pattern) {
      pattern->resize(top);
      for (size_t i = 0; i < top; ++i) (*pattern)[i] = acts[i] > 0.f;
    }
    double s = 0;
    for (size_t i = 0; i < g.size(); ++i) s += double(g[i]) * acts[top + i];
    return s;
  };
  std::vector<bool> base, other;
  run(x, &base);
  std::vector<float> d(p.acts(), 0.f);
  std::copy(g.begin(), g.end(), d.begin() + long(top));
  be.upload(*db, d.data());
  be.mlp_fused_backward(p, *wb, *ab, *db, *dxb);
  be.download(*dxb, dx.data());
  const double h = std::ldexp(1.0, -8);
  double err = 0, mx = 0;
  size_t skipped = 0;
  std::vector<float> xs = x;
  for (size_t i = 0; i < x.size(); ++i) {
    double f[4];
    bool kink = false;
    const double steps[4] = {2 * h, h, -h, -2 * h};
    for (int k = 0; k < 4; ++k) {
      xs[i] = float(double(x[i]) + steps[k]);
      f[k] = run(xs, &other);
      kink = kink || other != base;
    }
    xs[i] = x[i];
    if (kink) {
      ++skipped;
      continue;
    }
    const double num = (-f[0] + 8 * f[1] - 8 * f[2] + f[3]) / (12 * h);
    err = std::max(err, std::fabs(dx[i] - num));
    mx = std::max(mx, std::fabs(num));
  }
  GradientResult r;
  r.op = "mlp_fused_backward";
  r.variant = std::to_string(p.n) + " x " + std::to_string(p.in_dim) + " -> " + std::to_string(p.depth) + " x " +
              std::to_string(p.width) + " -> " + std::to_string(p.out_dim) +
              (skipped ? ", " + std::to_string(skipped) + " coordinates at a kink skipped" : "");
  r.backend = be.kind_name();
  r.error = mx > 0 ? err / mx : err;
  // Linear between kinks, so only float rounding: about 2^-24 |L| / h times the growth of
  // rounding through the layers; measured 6.5e-5 (3 x 8) and 1.4e-4 (2 x 64). A wrong
  // gradient is off by O(1).
  r.tolerance = 1e-3;
  r.pass = std::isfinite(r.error) && r.error <= r.tolerance && skipped * 4 < x.size();
  return r;
}

// The output activation: L(z) = <g, inr_output(z)>, smooth; z over [-4, 4].
GradientResult check_inr_output(Backend& be, uint32_t n, uint32_t ch, uint32_t kind, uint64_t seed) {
  const InrOutputParams p{n, ch, 1.3f, kind};
  Rng rng(seed);
  std::vector<float> z(size_t(n) * ch), g(z.size()), dz(z.size()), img(z.size());
  for (auto& v : z) v = std::ldexp(std::round(std::ldexp(rng.uniform(-4.f, 4.f), 16)), -16);  // exact steps
  if (kind == 1)  // the ReLU: keep every step on one side of the kink
    for (auto& v : z) v = v < 0 ? std::min(v, -0.25f) : std::max(v, 0.25f);
  for (auto& v : g) v = rng.uniform(-1.f, 1.f);
  auto zb = be.alloc(z.size()), gb = be.alloc(z.size()), ob = be.alloc(z.size());
  be.upload(*zb, z.data());
  be.upload(*gb, g.data());
  be.inr_output_backward(p, *zb, *gb, *ob);
  be.download(*ob, dz.data());
  GradientResult r = compare(z, dz, every(z.size(), 1), std::ldexp(1.0, -5), [&](const std::vector<float>& zs) {
    be.upload(*zb, zs.data());
    be.inr_output(p, *zb, *ob);
    be.download(*ob, img.data());
    return dot(g, img);
  });
  r.op = "inr_output_backward";
  r.variant = std::to_string(n) + " x " + std::to_string(ch) + " kind " + std::to_string(kind);
  r.backend = be.kind_name();
  r.tolerance = 1e-4;  // h = 2^-5: truncation h^4 |f^(5)| / 30 ~ 3e-7; rounding of img ~ 2^-24 / h ~ 5e-6
  r.pass = std::isfinite(r.error) && r.error <= r.tolerance;
  return r;
}

// The hash-grid encoding: L(p, table) = <g, hash_encode(p; table)>. L is linear in the table, so
// the difference quotient is exact up to L's rounding (2^-24 |L| / h); it is multilinear in
// each coordinate inside a cell, so coordinates are drawn at least 3 h (in cells) from every
// level's cell boundaries, and one point lies outside [-1, 1], where the clamp gives 0.
// Checks hash_encode_backward with hash_grad_finalize (dL/dtable) and
// hash_encode_backward_input (dL/dp).
std::vector<GradientResult> check_hash(Backend& be, const HashEncodeParams& p, uint64_t seed) {
  const size_t np = size_t(p.n) * p.dims, nw = size_t(p.n) * p.width(), nt = p.params();
  Rng rng(seed);
  const double hx = std::ldexp(1.0, -9), ht = std::ldexp(1.0, -4);
  std::vector<float> x(np), g(nw), t(nt), enc(nw), dx(np), dt(nt);
  for (size_t i = 0; i < np; ++i) {
    for (;;) {
      const float v = std::ldexp(std::round(std::ldexp(rng.uniform(-0.95f, 0.95f), 20)), -20);
      bool clear = true;
      for (uint32_t l = 0; l < p.levels; ++l) {
        const double u = (double(v) + 1) * 0.5 * p.resolution(l), margin = 3 * hx * 0.5 * p.resolution(l);
        clear = clear && std::fabs(u - std::round(u)) > margin;
      }
      if (clear) {
        x[i] = v;
        break;
      }
    }
  }
  x[0] = 1.25f;  // outside: clamped
  for (auto& v : g) v = rng.uniform(-1.f, 1.f);
  for (auto& v : t) v = rng.uniform(-1.f, 1.f);
  auto xb = be.alloc(np), gb = be.alloc(nw), tb = be.alloc(nt), ob = be.alloc(nw), db = be.alloc(np);
  auto acc = be.alloc(2 * nt), dtb = be.alloc(nt);
  be.upload(*xb, x.data());
  be.upload(*gb, g.data());
  be.upload(*tb, t.data());
  be.hash_encode_backward_input(p, *xb, *tb, *gb, *db);
  be.hash_encode_backward(p, *xb, *gb, *acc);
  be.hash_grad_finalize({uint32_t(nt), 0}, *acc, *dtb);
  be.download(*db, dx.data());
  be.download(*dtb, dt.data());
  auto loss = [&](const std::vector<float>& xs, const std::vector<float>& ts) {
    be.upload(*xb, xs.data());
    be.upload(*tb, ts.data());
    be.hash_encode(p, *xb, *tb, *ob);
    be.download(*ob, enc.data());
    return dot(g, enc);
  };
  const std::string v = std::to_string(p.n) + " points x " + std::to_string(p.dims) + " dims, " + std::to_string(p.levels) +
                        " levels, T 2^" + std::to_string(p.log2_size) +
                        (p.alpha < float(p.levels) ? ", alpha " + std::to_string(p.alpha).substr(0, 4) : "");
  GradientResult rx = compare(x, dx, every(np, 1), hx, [&](const std::vector<float>& xs) { return loss(xs, t); });
  GradientResult rt = compare(t, dt, every(nt, std::max<size_t>(1, nt / 200)), ht, [&](const std::vector<float>& ts) { return loss(x, ts); });
  rx.op = "hash_encode_backward_input", rt.op = "hash_encode_backward";
  for (GradientResult* r : {&rx, &rt}) {
    r->variant = v;
    r->backend = be.kind_name();
    r->tolerance = 1e-4;  // L's rounding over h: about 1e-5 of the gradient at h = 2^-9, less at 2^-4
    r->pass = std::isfinite(r->error) && r->error <= r->tolerance;
  }
  return {rx, rt};
}

// A prior's gradient kernel run on n seeded values in [lo, hi) on a grid of 2^-16 (exact
// steps), accumulating into zeros: the values and the gradient, for compare().
std::pair<std::vector<float>, std::vector<float>> prior_gradient(Backend& be, size_t n, uint64_t seed, float lo, float hi,
                                                                 const std::function<void(const View&, const View&)>& op) {
  Rng rng(seed);
  std::vector<float> x(n), g(n, 0.f);
  for (auto& v : x) v = std::ldexp(std::round(std::ldexp(rng.uniform(lo, hi), 16)), -16);
  auto xb = be.alloc(n), gb = be.alloc(n);
  be.upload(*xb, x.data());
  be.upload(*gb, g.data());
  op(*xb, *gb);
  be.download(*gb, g.data());
  return {x, g};
}

// The smoothed TV prior: L(x) = weight TV(x) computed here in double (the formula of
// TvGradParams), its gradient from tv_grad into zeros; planes of 5 x 4 and a single row.
GradientResult check_tv_grad(Backend& be, const TvGradParams& p, uint64_t seed) {
  const size_t W = p.width, H = p.height, n = W * H * p.planes;
  const auto [x, g] = prior_gradient(be, n, seed, 0.f, 1.f, [&](const View& xb, const View& gb) { be.tv_grad(p, xb, gb); });
  GradientResult r = compare(x, g, every(n, 1), std::ldexp(1.0, -9), [&](const std::vector<float>& v) {
    double tv = 0;
    for (size_t o = 0; o < n; o += W * H)
      for (size_t i = 0; i < H; ++i)
        for (size_t j = 0; j < W; ++j) {
          const double c = v[o + i * W + j], dx = j + 1 < W ? v[o + i * W + j + 1] - c : 0, dy = i + 1 < H ? v[o + (i + 1) * W + j] - c : 0;
          tv += std::sqrt(dx * dx + dy * dy + double(p.eps2));
        }
    return double(p.weight) * tv;
  });
  r.op = "tv_grad";
  r.variant = std::to_string(p.planes) + " planes of " + std::to_string(H) + "x" + std::to_string(W) + ", eps2 " + std::to_string(p.eps2);
  r.backend = be.kind_name();
  // h = 2^-9 against curvature 1 / sqrt(eps2) = 10: truncation (10 h)^4 / 30 ~ 5e-8; the float
  // gradient's own rounding about 1e-6.
  r.tolerance = 1e-4;
  r.pass = std::isfinite(r.error) && r.error <= r.tolerance;
  return r;
}

// The motion-TV prior: L(x) = weight TVt(x) in double (the formula of MotionTvGradParams), its
// gradient from motion_tv_grad into zeros; 3 frames of 4 points, and one frame (no pairs: 0).
GradientResult check_motion_tv_grad(Backend& be, const MotionTvGradParams& p, uint64_t seed) {
  const size_t P = p.points, F = p.frames, n = 2 * P * F;
  const auto [x, g] =
      prior_gradient(be, n, seed, -0.5f, 0.5f, [&](const View& xb, const View& gb) { be.motion_tv_grad(p, xb, gb); });
  GradientResult r = compare(x, g, every(n, 1), std::ldexp(1.0, -9), [&](const std::vector<float>& v) {
    double tv = 0;
    for (size_t f = 0; f + 1 < F; ++f)
      for (size_t i = 0; i < P; ++i) {
        const double ax = double(v[2 * ((f + 1) * P + i)]) - v[2 * (f * P + i)];
        const double ay = double(v[2 * ((f + 1) * P + i) + 1]) - v[2 * (f * P + i) + 1];
        tv += std::sqrt(ax * ax + ay * ay + double(p.eps2));
      }
    return double(p.weight) * tv;
  });
  r.op = "motion_tv_grad";
  r.variant = std::to_string(F) + " frames of " + std::to_string(P) + " points, eps2 " + std::to_string(p.eps2);
  r.backend = be.kind_name();
  r.tolerance = 1e-4;  // as tv_grad's: the same curvature (eps2 1e-2) and step
  r.pass = std::isfinite(r.error) && r.error <= r.tolerance;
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
  out.push_back(check_encode(be, {5, 2, 10, 0, 6.5f}, std::ldexp(1.0, -13), 2e-4, seed + 7));  // coarse to fine
  out.push_back(check_encode(be, {3, 2, 16}, std::ldexp(1.0, -19), 2e-4, seed + 2));
  for (const auto& r : check_mlp(be, 5, 7, 6, seed + 3)) out.push_back(r);
  for (const auto& r : check_mlp(be, 3, 15, 2, seed + 4)) out.push_back(r);
  out.push_back(check_mlp_fused(be, {6, 5, 8, 3, 3}, seed + 8));
  out.push_back(check_mlp_fused(be, {17, 11, 64, 2, 2}, seed + 9));  // the Motion MLP's shape, two tiles
  // Hash grids: dense 2-D levels; hashed levels (a table of 2^6 entries); 3-D with coarse to fine.
  for (const HashEncodeParams& h : {HashEncodeParams{9, 2, 3, 2, 12, 3, 1.5f}, HashEncodeParams{9, 2, 4, 2, 6, 4, 1.6f},
                                    HashEncodeParams{7, 3, 3, 2, 8, 2, 1.5f, 1.6f}})
    for (const auto& r : check_hash(be, h, seed + 10)) out.push_back(r);
  for (const Conv2dParams& c : {Conv2dParams{2, 3, 5, 4, 3, 1, 0}, Conv2dParams{3, 2, 5, 6, 3, 2, 0}, Conv2dParams{3, 2, 4, 3, 1, 2, 0}})
    for (const auto& r : check_conv2d(be, c, seed + 11)) out.push_back(r);
  for (const BatchNormParams& b : {BatchNormParams{3, 10, 1e-5f}, BatchNormParams{2, 25, 1e-5f}})
    for (const auto& r : check_batch_norm(be, b, seed + 14)) out.push_back(r);
  const LeakyReluParams lr{40, 0.2f};
  out.push_back(check_layer(be, "leaky_relu_backward", "40 values, slope 0.2", 40, 40,
                            [&](const View& x, const View& y) { be.leaky_relu(lr, x, y); },
                            [&](const View& x, const View& g, const View& dx) { be.leaky_relu_backward(lr, x, g, dx); }, seed + 12));
  for (const UpsampleParams& u : {UpsampleParams{2, 3, 4}, UpsampleParams{1, 1, 5}})
    out.push_back(check_layer(be, "upsample2x_backward", std::to_string(u.planes) + " planes of " + std::to_string(u.h) + "x" + std::to_string(u.w),
                              u.in_size(), u.out_size(), [&](const View& x, const View& y) { be.upsample2x(u, x, y); },
                              [&](const View& x, const View& g, const View& dx) {
                                (void)x;
                                be.upsample2x_backward(u, g, dx);
                              }, seed + 13));
  out.push_back(check_tv_grad(be, {5, 4, 2, 0.7f, 1e-2f}, seed + 15));
  out.push_back(check_tv_grad(be, {9, 1, 1, 1.3f, 1e-2f}, seed + 16));
  out.push_back(check_motion_tv_grad(be, {4, 3, 0.9f, 1e-2f}, seed + 17));
  out.push_back(check_motion_tv_grad(be, {6, 2, 1.1f, 1e-2f}, seed + 18));
  out.push_back(check_inr_output(be, 9, 3, 0, seed + 5));
  out.push_back(check_inr_output(be, 9, 3, 2, seed + 6));
  return out;
}

}  // namespace stinr
