// ADMM and Wiener: each reaches the exact closed-form answer of its quadratic problem (a dense
// solve in double), ADMM without crop reaches the Wiener filter, and ADMM-TV lowers the data
// residual, keeps x (nearly) >= 0 and agrees across backends.
#include <algorithm>
#include <optional>
#include <string>
#include <cmath>
#include <vector>

#include "core/rng.hpp"
#include "helpers.hpp"
#include "recon/admm.hpp"
#include "recon/wiener.hpp"
#include "pipeline/reconstruct.hpp"
#include "plan/plan.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

using namespace stinr;

namespace {

// The circular convolution M on a py x px grid as a dense matrix (row i, column j, row-major
// over the grid), with the PSF's centre pixel at the origin as in psf_spectrum.
std::vector<double> dense_circular(const Video& psf, int py, int px) {
  const int h = psf.shape.height, w = psf.shape.width, n = py * px;
  std::vector<double> k(size_t(n), 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      k[size_t(((y - h / 2) % py + py) % py) * px + size_t(((x - w / 2) % px + px) % px)] = psf.at(0, 0, y, x);
  std::vector<double> M(size_t(n) * n);
  for (int iy = 0; iy < py; ++iy)
    for (int ix = 0; ix < px; ++ix)
      for (int jy = 0; jy < py; ++jy)
        for (int jx = 0; jx < px; ++jx)
          M[size_t(iy * px + ix) * n + size_t(jy * px + jx)] =
              k[size_t((iy - jy + py) % py) * px + size_t((ix - jx + px) % px)];
  return M;
}

// argmin_x 1/2 ||A x - y||^2 + lambda/2 ||x||^2 for dense A (m x n).
std::vector<double> ridge(const std::vector<double>& A, const std::vector<float>& y, int m, int n, double lambda) {
  std::vector<double> N(size_t(n) * n, 0.0), b(size_t(n), 0.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double s = 0;
      for (int k = 0; k < m; ++k) s += A[size_t(k) * n + i] * A[size_t(k) * n + j];
      N[size_t(i) * n + j] = s + (i == j ? lambda : 0.0);
    }
    for (int k = 0; k < m; ++k) b[size_t(i)] += A[size_t(k) * n + i] * y[size_t(k)];
  }
  return test::dense_solve(N, b, n);
}

std::vector<float> random_meas(size_t n, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> y(n);
  for (auto& v : y) v = rng.uniform(0.f, 1.f);
  return y;
}

// max |a - b| / max |b| over the top-left h x w of b's py x px grid (a is h x w).
double rel_err(const std::vector<float>& a, const std::vector<double>& b, int h, int w, int px) {
  double err = 0, mx = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double e = b[size_t(y) * px + x];
      err = std::max(err, std::fabs(a[size_t(y) * w + x] - e));
      mx = std::max(mx, std::fabs(e));
    }
  return err / mx;
}

}  // namespace

TEST_CASE("Wiener is the closed-form answer of its problem, with and without crop") {
  const int h = 6, w = 8;
  const double lambda = 0.05;
  const Video psf = test::random_psf(h, w, 3);
  const std::vector<float> y = random_meas(size_t(h) * w, 5);
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    for (bool crop : {true, false}) {
      CAPTURE(crop);
      Wiener wf(*be, psf, 1, float(lambda), crop);
      const int py = wf.grid().ny, px = wf.grid().nx, n = py * px;
      // 1/2 ||M x - C^T y||^2 + lambda/2 ||x||^2 on the grid.
      std::vector<float> cty(size_t(n), 0.f);
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) cty[size_t(r) * px + c] = y[size_t(r) * w + c];
      const std::vector<double> exact = ridge(dense_circular(psf, py, px), cty, n, n, lambda);
      auto yb = be->alloc(y.size()), xb = be->alloc(y.size());
      be->upload(*yb, y.data());
      wf.solve(*yb, *xb);
      std::vector<float> x(y.size());
      be->download(*xb, x.data());
      CHECK(rel_err(x, exact, h, w, px) < 1e-5);
    }
  }
}

TEST_CASE("ADMM with a quadratic prior reaches the closed-form answer of the cropped problem") {
  const int h = 5, w = 6;
  const double lambda = 0.02;
  const Video psf = test::random_psf(h, w, 4);
  const std::vector<float> y = random_meas(size_t(h) * w, 6);
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    auto yb = be->alloc(y.size());
    be->upload(*yb, y.data());
    AdmmConfig cfg;
    cfg.mu1 = 0.05f, cfg.mu2 = 0.05f, cfg.mu3 = 0.05f, cfg.tau = 0;  // measured: 8e-7 after 250 iterations
    cfg.prior = AdmmConfig::Prior::Quadratic;
    cfg.quadratic_weight = float(lambda);
    cfg.iterations = 300;
    Admm admm(*be, psf, *yb, 1, cfg);
    const int py = admm.grid().ny, px = admm.grid().nx, n = py * px;
    // The rows of M that the crop keeps: 1/2 ||C M x - y||^2 + lambda/2 ||x||^2.
    const std::vector<double> M = dense_circular(psf, py, px);
    std::vector<double> CM(size_t(h) * w * n);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        std::copy_n(M.begin() + std::ptrdiff_t(size_t(r * px + c) * n), n, CM.begin() + std::ptrdiff_t(size_t(r * w + c) * n));
    const std::vector<double> exact = ridge(CM, y, h * w, n, lambda);
    while (!admm.done()) admm.step();
    std::vector<float> x(y.size());
    be->download(admm.estimate(), x.data());
    CHECK(rel_err(x, exact, h, w, px) < 1e-4);
  }
}

TEST_CASE("ADMM without crop and with a quadratic prior reaches the Wiener filter") {
  const int h = 12, w = 10;
  const float lambda = 0.05f;
  Video psf = test::random_psf(h, w, 7);
  const std::vector<float> y = random_meas(size_t(2) * h * w, 8);
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    auto yb = be->alloc(y.size()), xb = be->alloc(y.size());
    be->upload(*yb, y.data());
    Wiener wf(*be, psf, 2, lambda, false);
    wf.solve(*yb, *xb);
    std::vector<float> xw(y.size()), xa(y.size());
    be->download(*xb, xw.data());
    AdmmConfig cfg;
    cfg.mu1 = 0.05f, cfg.mu2 = 0.05f, cfg.mu3 = 0.05f, cfg.tau = 0;  // measured: 8e-7 after 250 iterations
    cfg.prior = AdmmConfig::Prior::Quadratic;
    cfg.quadratic_weight = lambda;
    cfg.crop = false;
    cfg.iterations = 300;
    Admm admm(*be, psf, *yb, 2, cfg);
    while (!admm.done()) admm.step();
    be->download(admm.estimate(), xa.data());
    double err = 0, mx = 0;
    for (size_t i = 0; i < xw.size(); ++i) {
      err = std::max(err, double(std::fabs(xa[i] - xw[i])));
      mx = std::max(mx, double(std::fabs(xw[i])));
    }
    CHECK(err < 1e-4 * mx);
  }
}

TEST_CASE("ADMM-TV lowers the data residual, keeps x nearly >= 0 and agrees across backends") {
  const int h = 24, w = 20;
  const Video psf = test::random_psf(h, w, 2);
  // Two frames of a bright square, convolved on the CPU by ADMM's own model: y = C M x.
  std::vector<float> y(size_t(2) * h * w, 0.f);
  Video truth(Shape{2, 1, h, w});
  for (int f = 0; f < 2; ++f)
    for (int r = 6; r < 16; ++r)
      for (int c = 5 + f; c < 12 + f; ++c) truth.at(f, 0, r, c) = 1.f;
  {
    Wiener probe(test::cpu(), psf, 1, 1.f);  // only for the grid size
    const int py = probe.grid().ny, px = probe.grid().nx;
    const std::vector<double> M = dense_circular(psf, py, px);
    for (int f = 0; f < 2; ++f)
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
          double s = 0;
          for (int jr = 0; jr < h; ++jr)
            for (int jc = 0; jc < w; ++jc) s += M[size_t(r * px + c) * py * px + size_t(jr * px + jc)] * truth.at(f, 0, jr, jc);
          y[size_t(f) * h * w + size_t(r) * w + c] = float(s);
        }
  }
  double norm = 0;
  for (float v : y) norm += double(v) * v;
  for (auto& v : y) v = float(v / std::sqrt(norm / 2));  // the tutorial's units: unit norm per frame
  std::vector<std::vector<float>> results;
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    auto yb = be->alloc(y.size());
    be->upload(*yb, y.data());
    Video p = psf;
    double e = 0;
    for (float v : p.data) e += double(v) * v;
    for (auto& v : p.data) v = float(v / std::sqrt(e));
    AdmmConfig cfg;
    cfg.iterations = 60;
    Admm admm(*be, p, *yb, 2, cfg);
    admm.step();
    const double r1 = admm.data_residual();
    while (!admm.done()) admm.step();
    const double r60 = admm.data_residual();
    CHECK(r60 < 0.2 * r1);
    std::vector<float> x(y.size());
    be->download(admm.estimate(), x.data());
    // The split variable w is >= 0 exactly and x approaches it: its negative part is small.
    const float lo = *std::min_element(x.begin(), x.end()), hi = *std::max_element(x.begin(), x.end());
    CHECK(lo > -0.01f * hi);
    results.push_back(x);
  }
  if (results.size() == 2) {
    double err = 0, mx = 0;
    for (size_t i = 0; i < results[0].size(); ++i) {
      err = std::max(err, double(std::fabs(results[0][i] - results[1][i])));
      mx = std::max(mx, double(std::fabs(results[0][i])));
    }
    CHECK(err < 1e-4 * mx);  // the FFTs differ in rounding (bounded parity); everything else is exact
  }
}

TEST_CASE("plain admm and wiener take their weights from the noise: the rule's value, smaller with more photons, better than the fixed one at 10 photons") {
  Backend& be = test::cpu();
  const int N = 48, F = 4;
  auto sim = [&](double photons) {
    SensorModel sensor;
    sensor.photons = photons;
    return simulate(be, render_scene("hand", F, 1, N, N, 1), microlens_psf(N, N, 1, 1, MicrolensMask{}), sensor, 3);
  };
  const Simulation dim = sim(10), bright = sim(1000);
  auto run = [&](const Simulation& s, const std::string& method, std::optional<float> weight) {
    pipeline::Options o;
    o.method = method;
    o.truth = s.truth;
    o.history = false;
    if (method == "admm") o.admm.tv = weight, o.admm.iters = 60;
    else o.wiener.lambda = weight;
    return pipeline::reconstruct(be, s.psf, s.sensor.counts, o);
  };
  for (const char* method : {"admm", "wiener"}) {
    CAPTURE(method);
    const bool admm = std::string(method) == "admm";
    const pipeline::Result d10 = run(dim, method, std::nullopt), d1000 = run(bright, method, std::nullopt);
    const float w10 = admm ? d10.tv : d10.lambda, w1000 = admm ? d1000.tv : d1000.lambda;
    CHECK(w1000 < w10 / 3);  // photons^-0.67 (ADMM, through FISTA's rule) or ^-0.44 (Wiener) over 100x
    if (!admm) CHECK(w10 == doctest::Approx(wiener_lambda_rule(measure_noise(dim.sensor.counts).photons)).epsilon(1e-6));
    // The default is that weight given explicitly: the same bits.
    const pipeline::Result again = run(dim, method, w10);
    CHECK(again.frames.data == d10.frames.data);
    // At 10 photons it beats the fixed weight the method had before (tau 1e-7, lambda 1): measured
    // ADMM 22.87 against 18.35 dB, Wiener 21.46 against 20.24.
    const pipeline::Result fixed = run(dim, method, admm ? 1e-7f : 1.f);
    CHECK(d10.quality->psnr_mean > fixed.quality->psnr_mean + (admm ? 2.0 : 0.3));
  }
}
