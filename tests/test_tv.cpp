// The TV prox (FGP) against an independent solver: Chambolle-Pock in double.
#include <cmath>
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
