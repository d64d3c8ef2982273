// FISTA: with a quadratic regulariser it reaches the closed-form Tikhonov answer; with TV it
// lowers the objective and keeps x >= 0; the drive loop's divergence guard rolls a diverging
// FISTA back with a halved step and stops an algorithm it cannot roll back.
#include <cmath>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "helpers.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/drive.hpp"
#include "recon/fista.hpp"
#include "recon/weighted_operator.hpp"
#include "core/metrics.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

using namespace stinr;

TEST_CASE("FISTA with a quadratic regulariser reaches the closed-form Tikhonov solution") {
  const int h = 6, w = 7, n = h * w;
  const double lambda = 0.01;
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    DiffuserModel A(*be, test::random_psf(h, w, 4), 1);
    // Dense A, one column per unit vector, in double.
    std::vector<double> Ad(size_t(n) * n);
    auto e = be->alloc(n), col = be->alloc(n);
    for (int j = 0; j < n; ++j) {
      std::vector<float> u(static_cast<size_t>(n), 0.f), c(static_cast<size_t>(n));
      u[size_t(j)] = 1.f;
      be->upload(*e, u.data());
      A.apply(*e, *col);
      be->download(*col, c.data());
      for (int i = 0; i < n; ++i) Ad[size_t(i) * n + j] = c[size_t(i)];
    }
    Rng rng(9);
    std::vector<float> y(static_cast<size_t>(n));
    for (auto& v : y) v = rng.uniform(0.f, 0.05f);
    // (A^T A + lambda I) x = A^T y
    std::vector<double> M(size_t(n) * n, 0.0), v(size_t(n), 0.0);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        double s = 0;
        for (int k = 0; k < n; ++k) s += Ad[size_t(k) * n + i] * Ad[size_t(k) * n + j];
        M[size_t(i) * n + j] = s + (i == j ? lambda : 0.0);
      }
      for (int k = 0; k < n; ++k) v[size_t(i)] += Ad[size_t(k) * n + i] * y[size_t(k)];
    }
    const std::vector<double> exact = test::dense_solve(M, v, n);

    auto yb = be->alloc(n);
    be->upload(*yb, y.data());
    FistaConfig cfg;
    cfg.reg = FistaConfig::Reg::Tikhonov;
    cfg.weight = float(lambda);
    cfg.iterations = 3000;
    Fista f(A, *yb, cfg);
    while (!f.done()) f.step();
    std::vector<float> x(static_cast<size_t>(n));
    be->download(f.x(), x.data());
    double err = 0, mx = 0;
    for (int i = 0; i < n; ++i) {
      err = std::max(err, std::fabs(x[size_t(i)] - exact[size_t(i)]));
      mx = std::max(mx, std::fabs(exact[size_t(i)]));
    }
    CHECK(err < 1e-3 * mx);
  }
}

TEST_CASE("FISTA-TV lowers the data residual and keeps x >= 0") {
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    const int h = 24, w = 20;
    DiffuserModel A(*be, test::random_psf(h, w, 2), 2);
    Video truth(Shape{2, 1, h, w});
    for (int f = 0; f < 2; ++f)
      for (int y = 6; y < 16; ++y)
        for (int x = 5 + f; x < 12 + f; ++x) truth.at(f, 0, y, x) = 1.f;
    auto xb = be->alloc(truth.data.size()), yb = be->alloc(truth.data.size());
    be->upload(*xb, truth.data.data());
    A.apply(*xb, *yb);
    FistaConfig cfg;
    cfg.weight = 1e-4f;
    cfg.iterations = 60;
    Fista f(A, *yb, cfg);
    f.step();
    const double r1 = f.data_residual();
    while (!f.done()) f.step();
    const double r60 = f.data_residual();
    CHECK(r60 < 0.2 * r1);
    std::vector<float> x(truth.data.size());
    be->download(f.x(), x.data());
    for (float v : x) CHECK(v >= 0.f);
  }
}

namespace {

// The test problem above: two frames of a bright rectangle through a random PSF.
struct Problem {
  DiffuserModel A;
  BufferPtr y;
  double zero = 0;  // 1/2 ||y||^2
  Problem(Backend& be, int h, int w) : A(be, test::random_psf(h, w, 2), 2) {
    Video truth(Shape{2, 1, h, w});
    for (int f = 0; f < 2; ++f)
      for (int r = h / 4; r < 3 * h / 4; ++r)
        for (int c = w / 4 + f; c < w / 2 + f; ++c) truth.at(f, 0, r, c) = 1.f;
    auto xb = be.alloc(truth.data.size());
    y = be.alloc(truth.data.size());
    be.upload(*xb, truth.data.data());
    A.apply(*xb, *y);
    std::vector<float> yh(truth.data.size());
    be.download(*y, yh.data());
    for (float v : yh) zero += 0.5 * double(v) * v;
  }
};

// An algorithm object that blows up at one iteration, for the guard's give-up paths.
struct Exploding {
  int k = 0, at = 5, iterations = 50;
  bool nan = true;
  void step() { ++k; }
  bool done() const { return k >= iterations; }
  int iteration() const { return k; }
  double data_residual() const { return k >= at ? (nan ? std::nan("") : 1e30) : 1.0 / k; }
};

}  // namespace

TEST_CASE("the divergence guard: FISTA with 8x the stable step diverges, and rolls back to a good answer") {
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    Problem p(*be, 24, 20);
    FistaConfig cfg;  // quadratic: no x >= 0 clamp to hold the iterates at zero
    cfg.reg = FistaConfig::Reg::Tikhonov;
    cfg.weight = 1e-4f;
    cfg.iterations = 60;
    cfg.step_scale = 8;
    {  // unguarded: the residual grows past the zero image's by orders of magnitude
      Fista f(p.A, *p.y, cfg);
      for (int i = 0; i < 30; ++i) f.step();
      const double r = f.data_residual();
      CHECK((!std::isfinite(r) || r > 1e3 * p.zero));
    }
    Fista f(p.A, *p.y, cfg);
    std::vector<std::string> notes;
    DriveHooks hooks;
    hooks.on_rollback = [&](const std::string& s) { notes.push_back(s); };
    const int rollbacks = drive(f, "fista", p.zero, DivergenceGuard{}, hooks);
    CHECK(rollbacks >= 1);
    CHECK(rollbacks <= 3);
    CHECK(notes.size() == size_t(rollbacks));
    CHECK(f.step_scale() == doctest::Approx(8.0 / (1 << rollbacks)));
    REQUIRE(!notes.empty());
    CHECK(notes[0].find("fista: data residual") != std::string::npos);
    CHECK(notes[0].find("with the step halved to 4/L") != std::string::npos);
    CHECK(f.done());
    CHECK(f.data_residual() < 0.2 * p.zero);
    std::vector<float> x(p.A.domain().count());
    be->download(f.x(), x.data());
    for (float v : x) CHECK(std::isfinite(v));
  }
}

TEST_CASE("the divergence guard: FISTA state and restore replay the same bits") {
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    Problem p(*be, 16, 12);
    FistaConfig cfg;
    cfg.weight = 1e-4f;
    cfg.iterations = 20;
    Fista f(p.A, *p.y, cfg);
    for (int i = 0; i < 7; ++i) f.step();
    const FistaState s = f.state();
    while (!f.done()) f.step();
    const std::vector<float> a = f.state().x;
    f.restore(s);
    CHECK(f.iteration() == 7);
    while (!f.done()) f.step();
    CHECK(f.state().x == a);
  }
}

TEST_CASE("the divergence guard gives up with a Numerics error that names the settings") {
  auto error_of = [](auto& alg) {
    try {
      drive(alg, "alg", 1.0, DivergenceGuard{}, DriveHooks{0, nullptr, nullptr, [] { return std::string("--mu1 1e-30"); }});
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::Numerics);
      return std::string(e.what());
    }
    return std::string();
  };
  Exploding nan_at_5;  // no state(): stops at the first divergence
  const std::string a = error_of(nan_at_5);
  CHECK(a.find("alg: data residual nan at iteration 5: diverged (--mu1 1e-30)") != std::string::npos);
  Exploding big_at_20;
  big_at_20.at = 20, big_at_20.nan = false;
  const std::string b = error_of(big_at_20);
  CHECK(b.find("at iteration 20 (more than 10x the best") != std::string::npos);
  Exploding quiet;  // never diverges: no error, no rollback
  quiet.at = 1000;
  CHECK(drive(quiet, "alg", 1.0, DivergenceGuard{}) == 0);
}

TEST_CASE("FISTA on saturated measurements: leaving the clipped values out of the data term recovers the scene") {
  // A bright scene through a sensor whose full scale is below the brightest pixels: the clipped
  // values say only "at least this much". Fitted as measured, they pull the bright parts down;
  // weighted out (WeightedOperator), the rest of the measurement determines them.
  const int H = 48, W = 64;
  const Video truth = render_scene("hand", 1, 1, H, W, 1);
  Backend& be = test::cpu();
  const Simulation sim = simulate(be, truth, microlens_psf(H, W, 1, 1), SensorModel{1e5, 0, 16, 0.6e5}, 2);
  const Video& c = sim.sensor.counts;
  std::vector<float> w(c.data.size()), y(c.data.size()), yw(c.data.size());
  long clipped = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    w[i] = c.data[i] >= c.full_scale ? 0.f : 1.f;
    clipped += w[i] == 0.f;
    y[i] = c.data[i] / c.full_scale;
    yw[i] = y[i] * w[i];
  }
  REQUIRE(clipped > 50);
  double psnr[2];
  for (int weighted = 0; weighted < 2; ++weighted) {
    DiffuserModel model(be, sim.psf, 1);
    WeightedOperator wa(model, w);
    LinearOperator& A = weighted ? static_cast<LinearOperator&>(wa) : model;
    auto yb = be.alloc(y.size());
    be.upload(*yb, (weighted ? yw : y).data());
    FistaConfig cfg;
    cfg.weight = 1e-4f, cfg.iterations = 150;
    Fista f(A, *yb, cfg);
    while (!f.done()) f.step();
    Video rec(truth.shape);
    be.download(f.x(), rec.data.data());
    psnr[weighted] = evaluate(truth, rec, true).psnr_mean;
  }
  MESSAGE("saturated FISTA: PSNR " << psnr[0] << " dB fitted as measured, " << psnr[1] << " dB with the clipped values left out");
  CHECK(psnr[1] > psnr[0] + 1.0);
}
