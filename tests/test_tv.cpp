// The TV prox (FGP) against an independent solver: Chambolle-Pock in double.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"
#include "recon/tv_prox.hpp"

using namespace stinr;

namespace {

// Forward differences with zero past the last row / column, and their adjoint.
void grad(const std::vector<double>& x, int h, int w, std::vector<double>& gx, std::vector<double>& gy) {
  gx.assign(x.size(), 0);
  gy.assign(x.size(), 0);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      const size_t k = size_t(i) * w + j;
      if (i + 1 < h) gx[k] = x[k + w] - x[k];
      if (j + 1 < w) gy[k] = x[k + 1] - x[k];
    }
}
std::vector<double> grad_t(const std::vector<double>& gx, const std::vector<double>& gy, int h, int w) {
  std::vector<double> x(gx.size(), 0);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < w; ++j) {
      const size_t k = size_t(i) * w + j;
      if (i + 1 < h) x[k + w] += gx[k], x[k] -= gx[k];
      if (j + 1 < w) x[k + 1] += gy[k], x[k] -= gy[k];
    }
  return x;
}
double objective(const std::vector<double>& x, const std::vector<double>& b, int h, int w, double mu) {
  std::vector<double> gx, gy;
  grad(x, h, w, gx, gy);
  double o = 0;
  for (size_t k = 0; k < x.size(); ++k) o += 0.5 * (x[k] - b[k]) * (x[k] - b[k]) + mu * std::hypot(gx[k], gy[k]);
  return o;
}

// min 1/2 ||x - b||^2 + mu TV(x) [+ x >= 0] by Chambolle-Pock, tau = sigma = 1 / sqrt(8).
std::vector<double> chambolle_pock(const std::vector<double>& b, int h, int w, double mu, bool nonneg, int iters) {
  const double tau = 1 / std::sqrt(8.0), sigma = tau;
  std::vector<double> x(b), xbar(b), y1(b.size(), 0), y2(b.size(), 0), gx, gy;
  for (int it = 0; it < iters; ++it) {
    grad(xbar, h, w, gx, gy);
    for (size_t k = 0; k < b.size(); ++k) {
      const double a = y1[k] + sigma * gx[k], c = y2[k] + sigma * gy[k], n = std::hypot(a, c);
      const double s = n > mu ? mu / n : 1.0;
      y1[k] = a * s;
      y2[k] = c * s;
    }
    const std::vector<double> kt = grad_t(y1, y2, h, w);
    for (size_t k = 0; k < b.size(); ++k) {
      double v = (x[k] - tau * kt[k] + tau * b[k]) / (1 + tau);
      if (nonneg) v = std::max(v, 0.0);
      xbar[k] = 2 * v - x[k];
      x[k] = v;
    }
  }
  return x;
}

}  // namespace

TEST_CASE("TV prox by FGP reaches the Chambolle-Pock minimiser on both backends") {
  const int h = 9, w = 11;
  for (Backend* be : test::backends())
    for (bool nonneg : {false, true})
      for (double mu : {0.05, 0.3}) {
        CAPTURE(be->kind_name());
        CAPTURE(nonneg);
        CAPTURE(mu);
        Rng rng(11);
        std::vector<float> bf(size_t(h) * w);
        for (auto& v : bf) v = rng.uniform(-0.3f, 1.f);
        const std::vector<double> b(bf.begin(), bf.end());
        const std::vector<double> ref = chambolle_pock(b, h, w, mu, nonneg, 20000);
        TvProx prox(*be, Shape{1, 1, h, w}, 1500);  // FGP converges as O(1/k^2)
        auto bb = be->alloc(bf.size()), xb = be->alloc(bf.size());
        be->upload(*bb, bf.data());
        prox.apply(*bb, *xb, float(mu), nonneg);
        std::vector<float> xf(bf.size());
        be->download(*xb, xf.data());
        const std::vector<double> x(xf.begin(), xf.end());
        double err = 0;
        for (size_t k = 0; k < x.size(); ++k) err = std::max(err, std::fabs(x[k] - ref[k]));
        CHECK(err < 2e-3);
        const double o_ref = objective(ref, b, h, w, mu);
        CHECK(objective(x, b, h, w, mu) <= o_ref * (1 + 1e-5));  // float rounding: ~1e-7 relative
        if (nonneg)
          for (double v : x) CHECK(v >= 0);
      }
}

TEST_CASE("TV prox: mu = 0 is the identity (or the clip), planes are independent, bad mu refused") {
  Backend& be = test::cpu();
  Rng rng(3);
  std::vector<float> b(2 * 6 * 7);
  for (auto& v : b) v = rng.uniform(-1.f, 1.f);
  auto bb = be.alloc(b.size()), xb = be.alloc(b.size());
  be.upload(*bb, b.data());
  TvProx prox(be, Shape{2, 1, 6, 7}, 50);
  prox.apply(*bb, *xb, 0.f, true);
  std::vector<float> x(b.size());
  be.download(*xb, x.data());
  for (size_t k = 0; k < b.size(); ++k) CHECK(x[k] == std::max(b[k], 0.f));
  // Plane 1 alone gives the same answer as plane 1 within a 2-plane run.
  prox.apply(*bb, *xb, 0.2f, false);
  be.download(*xb, x.data());
  TvProx one(be, Shape{1, 1, 6, 7}, 50);
  auto b1 = be.alloc(42), x1 = be.alloc(42);
  be.upload(*b1, b.data() + 42);
  one.apply(*b1, *x1, 0.2f, false);
  std::vector<float> y(42);
  be.download(*x1, y.data());
  for (size_t k = 0; k < 42; ++k) CHECK(y[k] == x[42 + k]);
  CHECK_THROWS_AS(prox.apply(*bb, *xb, -1.f, false), Error);
  CHECK_THROWS_AS(TvProx(be, Shape{1, 1, 4, 4}, 0), Error);
}

namespace {

// Space-time TV of a video of F frames of h x w (one channel): the forward differences along
// rows, columns and frames (the last scaled by mt), zero past the last row, column and frame.
struct Diff3 {
  int F, h, w;
  double mt;
  size_t n() const { return size_t(F) * h * w; }
  void apply(const std::vector<double>& x, std::vector<double> g[3]) const {
    for (int c = 0; c < 3; ++c) g[c].assign(n(), 0);
    for (int f = 0; f < F; ++f)
      for (int i = 0; i < h; ++i)
        for (int j = 0; j < w; ++j) {
          const size_t k = (size_t(f) * h + i) * w + j;
          if (i + 1 < h) g[0][k] = x[k + w] - x[k];
          if (j + 1 < w) g[1][k] = x[k + 1] - x[k];
          if (f + 1 < F) g[2][k] = mt * (x[k + size_t(h) * w] - x[k]);
        }
  }
  std::vector<double> adjoint(const std::vector<double> g[3]) const {
    std::vector<double> x(n(), 0);
    for (int f = 0; f < F; ++f)
      for (int i = 0; i < h; ++i)
        for (int j = 0; j < w; ++j) {
          const size_t k = (size_t(f) * h + i) * w + j;
          if (i + 1 < h) x[k + w] += g[0][k], x[k] -= g[0][k];
          if (j + 1 < w) x[k + 1] += g[1][k], x[k] -= g[1][k];
          if (f + 1 < F) x[k + size_t(h) * w] += mt * g[2][k], x[k] -= mt * g[2][k];
        }
    return x;
  }
  double objective(const std::vector<double>& x, const std::vector<double>& b, double mu, bool iso) const {
    std::vector<double> g[3];
    apply(x, g);
    double o = 0;
    for (size_t k = 0; k < n(); ++k)
      o += 0.5 * (x[k] - b[k]) * (x[k] - b[k]) +
           mu * (iso ? std::sqrt(g[0][k] * g[0][k] + g[1][k] * g[1][k] + g[2][k] * g[2][k])
                     : std::hypot(g[0][k], g[1][k]) + std::fabs(g[2][k]));
    return o;
  }
};

// min 1/2 ||x - b||^2 + mu TV_st(x) [+ x >= 0] by Chambolle-Pock in double.
std::vector<double> chambolle_pock_st(const Diff3& D, const std::vector<double>& b, double mu, bool iso, bool nonneg, int iters) {
  const double tau = 1 / std::sqrt(8.0 + 4 * D.mt * D.mt), sigma = tau;
  std::vector<double> x(b), xbar(b), y[3], g[3];
  for (auto& v : y) v.assign(b.size(), 0);
  for (int it = 0; it < iters; ++it) {
    D.apply(xbar, g);
    for (size_t k = 0; k < b.size(); ++k) {
      double a[3];
      for (int c = 0; c < 3; ++c) a[c] = y[c][k] + sigma * g[c][k];
      if (iso) {
        const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), s = n > mu ? mu / n : 1.0;
        for (int c = 0; c < 3; ++c) y[c][k] = a[c] * s;
      } else {
        const double n = std::hypot(a[0], a[1]), s = n > mu ? mu / n : 1.0;
        y[0][k] = a[0] * s, y[1][k] = a[1] * s, y[2][k] = std::clamp(a[2], -mu, mu);
      }
    }
    const std::vector<double> kt = D.adjoint(y);
    for (size_t k = 0; k < b.size(); ++k) {
      double v = (x[k] - tau * kt[k] + tau * b[k]) / (1 + tau);
      if (nonneg) v = std::max(v, 0.0);
      xbar[k] = 2 * v - x[k];
      x[k] = v;
    }
  }
  return x;
}

std::vector<float> run_prox(Backend& be, const Shape& s, const std::vector<float>& b, const TvProxConfig& cfg, float mu, bool nonneg) {
  TvProx prox(be, s, cfg);
  auto bb = be.alloc(b.size()), xb = be.alloc(b.size());
  be.upload(*bb, b.data());
  prox.apply(*bb, *xb, mu, nonneg);
  std::vector<float> x(b.size());
  be.download(*xb, x.data());
  return x;
}

}  // namespace

TEST_CASE("space-time TV prox reaches the Chambolle-Pock minimiser on both backends, isotropic and anisotropic in time") {
  const int F = 4, h = 7, w = 9;
  const Diff3 base{F, h, w, 1};
  Rng rng(21);
  std::vector<float> bf(base.n());
  for (auto& v : bf) v = rng.uniform(-0.3f, 1.f);
  const std::vector<double> b(bf.begin(), bf.end());
  for (Backend* be : test::backends())
    for (bool iso : {true, false})
      for (double mt : {0.5, 2.0})
        for (bool nonneg : {false, true}) {
          const double mu = 0.15;
          CAPTURE(be->kind_name());
          CAPTURE(iso);
          CAPTURE(mt);
          CAPTURE(nonneg);
          const Diff3 D{F, h, w, mt};
          const std::vector<double> ref = chambolle_pock_st(D, b, mu, iso, nonneg, 30000);
          const std::vector<float> xf =
              run_prox(*be, Shape{F, 1, h, w}, bf, TvProxConfig{3000, TimeTerm{float(mt), iso}, false}, float(mu), nonneg);
          const std::vector<double> x(xf.begin(), xf.end());
          double err = 0;
          for (size_t k = 0; k < x.size(); ++k) err = std::max(err, std::fabs(x[k] - ref[k]));
          CHECK(err < 2e-3);
          CHECK(D.objective(x, b, mu, iso) <= D.objective(ref, b, mu, iso) * (1 + 1e-5));
          if (nonneg)
            for (double v : x) CHECK(v >= 0);
        }
}

TEST_CASE("space-time TV prox: a temporal weight of 0 is the 2-D prox bit for bit; channels and frames couple as they should") {
  Backend& be = test::cpu();
  const Shape s{3, 2, 6, 7};
  Rng rng(5);
  std::vector<float> b(s.count());
  for (auto& v : b) v = rng.uniform(-0.5f, 1.f);
  for (bool nonneg : {false, true}) {
    const std::vector<float> flat = run_prox(be, s, b, TvProxConfig{40, std::nullopt, false}, 0.2f, nonneg);
    for (bool iso : {true, false}) {
      const std::vector<float> st = run_prox(be, s, b, TvProxConfig{40, TimeTerm{0.f, iso}, false}, 0.2f, nonneg);
      CHECK(std::memcmp(st.data(), flat.data(), flat.size() * sizeof(float)) == 0);
    }
  }
  // With a temporal weight, a frame's result depends on the next frame, never on the other channel.
  const std::vector<float> x0 = run_prox(be, s, b, TvProxConfig{40, TimeTerm{1.f, true}, false}, 0.2f, false);
  std::vector<float> b2 = b;
  const size_t plane = s.plane();
  for (size_t i = 0; i < plane; ++i) b2[(2 * 2 + 1) * plane + i] += 1.f;  // frame 2, channel 1
  const std::vector<float> x1 = run_prox(be, s, b2, TvProxConfig{40, TimeTerm{1.f, true}, false}, 0.2f, false);
  double ch0 = 0, ch1_f0 = 0;
  for (int f = 0; f < 3; ++f)
    for (size_t i = 0; i < plane; ++i) ch0 = std::max(ch0, double(std::fabs(x1[(2 * f) * plane + i] - x0[(2 * f) * plane + i])));
  for (size_t i = 0; i < plane; ++i) ch1_f0 = std::max(ch1_f0, double(std::fabs(x1[1 * plane + i] - x0[1 * plane + i])));
  CHECK(ch0 == 0);
  CHECK(ch1_f0 > 1e-3);  // frame 0 of channel 1 moved with frame 2 through frame 1
  CHECK_THROWS_AS(TvProx(be, s, TvProxConfig{20, TimeTerm{-1.f, true}, false}), Error);
}
