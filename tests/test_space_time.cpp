// FISTA with space-time TV (--method fista-st): it reaches the minimiser of its convex problem
// (an independent primal-dual solver in double); a temporal weight of 0 is frame-by-frame FISTA
// and the time-constant limit averaged FISTA, bit for bit; windows with overlap blend as the
// INR's; the weights come from the data's noise and motion.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"
#include "pipeline/baselines.hpp"
#include "pipeline/history.hpp"
#include "pipeline/option_table.hpp"
#include "pipeline/reconstruct.hpp"
#include "pipeline/windows.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/fista.hpp"
#include "sim/optics.hpp"
#include "sim/procedural.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

using namespace stinr;

namespace {

// A's matrix for one frame (the forward model is the same for every frame), in double.
std::vector<double> dense_frame_operator(Backend& be, DiffuserModel& A1, int n) {
  std::vector<double> M(size_t(n) * n);
  auto e = be.alloc(n), col = be.alloc(n);
  for (int j = 0; j < n; ++j) {
    std::vector<float> u(static_cast<size_t>(n), 0.f), c(static_cast<size_t>(n));
    u[size_t(j)] = 1.f;
    be.upload(*e, u.data());
    A1.apply(*e, *col);
    be.download(*col, c.data());
    for (int i = 0; i < n; ++i) M[size_t(i) * n + j] = c[size_t(i)];
  }
  return M;
}

// The objective 1/2 ||A x - y||^2 + lambda TV_st(x) of frames x (F x h x w, one channel).
double objective(const std::vector<double>& A, const std::vector<double>& x, const std::vector<float>& y, int F, int h, int w,
                 double lambda, double mu) {
  const int n = h * w;
  double r = 0;
  for (int f = 0; f < F; ++f)
    for (int i = 0; i < n; ++i) {
      double ax = 0;
      for (int j = 0; j < n; ++j) ax += A[size_t(i) * n + j] * x[size_t(f) * n + j];
      r += 0.5 * (ax - y[size_t(f) * n + i]) * (ax - y[size_t(f) * n + i]);
    }
  Video v(Shape{F, 1, h, w});
  for (size_t k = 0; k < x.size(); ++k) v.data[k] = float(x[k]);
  double tv = 0;
  for (int f = 0; f < F; ++f)
    for (int i = 0; i < h; ++i)
      for (int j = 0; j < w; ++j) {
        const size_t k = (size_t(f) * h + i) * w + j;
        const double di = i + 1 < h ? x[k + w] - x[k] : 0, dj = j + 1 < w ? x[k + 1] - x[k] : 0;
        const double dt = f + 1 < F ? mu * (x[k + size_t(n)] - x[k]) : 0;
        tv += std::sqrt(di * di + dj * dj + dt * dt);
      }
  return r + lambda * tv;
}

// min 1/2 ||A x - y||^2 + lambda TV_st(x) + indicator(x >= 0) by the primal-dual method of
// Condat and Vu in double (the data term by its gradient, TV by its dual), many iterations.
std::vector<double> condat_vu(const std::vector<double>& A, const std::vector<float>& y, int F, int h, int w, double lambda,
                              double mu, int iters) {
  const int n = h * w;
  const size_t N = size_t(F) * n;
  double LA = 0;  // ||A||^2 bound: the largest row sum of |A^T A|
  std::vector<double> AtA(size_t(n) * n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) AtA[size_t(i) * n + j] += A[size_t(k) * n + i] * A[size_t(k) * n + j];
  for (int i = 0; i < n; ++i) {
    double s = 0;
    for (int j = 0; j < n; ++j) s += std::fabs(AtA[size_t(i) * n + j]);
    LA = std::max(LA, s);
  }
  const double D2 = 8 + 4 * mu * mu, sigma = 1.0 / std::sqrt(D2), tau = 1.0 / (LA / 2 + sigma * D2) * 0.99;
  std::vector<double> x(N, 0.0), xn(N), p[3];
  for (auto& v : p) v.assign(N, 0.0);
  std::vector<double> Aty(N, 0.0);
  for (int f = 0; f < F; ++f)
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) Aty[size_t(f) * n + i] += A[size_t(k) * n + i] * y[size_t(f) * n + k];
  auto at = [&](int f, int i, int j) { return (size_t(f) * h + i) * w + j; };
  for (int it = 0; it < iters; ++it) {
    // x+ = P(x - tau (A^T A x - A^T y + D^T p))
    for (int f = 0; f < F; ++f)
      for (int i = 0; i < h; ++i)
        for (int j = 0; j < w; ++j) {
          const size_t k = at(f, i, j);
          double g = -Aty[k];
          for (int q = 0; q < n; ++q) g += AtA[size_t(i * w + j) * n + q] * x[size_t(f) * n + q];
          double dtp = 0;  // D^T p at k: -(p[k] - p[k - step]) per component
          dtp -= (i + 1 < h ? p[0][k] : 0) - (i > 0 ? p[0][k - w] : 0);
          dtp -= (j + 1 < w ? p[1][k] : 0) - (j > 0 ? p[1][k - 1] : 0);
          dtp -= mu * ((f + 1 < F ? p[2][k] : 0) - (f > 0 ? p[2][k - size_t(n)] : 0));
          xn[k] = std::max(0.0, x[k] - tau * (g + dtp));
        }
    // p+ = P_{|.| <= lambda}(p + sigma D (2 x+ - x))
    for (int f = 0; f < F; ++f)
      for (int i = 0; i < h; ++i)
        for (int j = 0; j < w; ++j) {
          const size_t k = at(f, i, j);
          auto bar = [&](size_t q) { return 2 * xn[q] - x[q]; };
          double a[3] = {i + 1 < h ? bar(k + w) - bar(k) : 0, j + 1 < w ? bar(k + 1) - bar(k) : 0,
                         f + 1 < F ? mu * (bar(k + size_t(n)) - bar(k)) : 0};
          double m = 0;
          for (int c = 0; c < 3; ++c) a[c] = p[c][k] + sigma * a[c], m += a[c] * a[c];
          const double s = std::sqrt(m) > lambda ? lambda / std::sqrt(m) : 1.0;
          for (int c = 0; c < 3; ++c) p[c][k] = a[c] * s;
        }
    x.swap(xn);
  }
  return x;
}

// A procedural scene of `klass` through a microlens PSF at `photons`.
Simulation scene(const char* klass, int frames, int h, int w, double photons, uint64_t seed, int channels = 1) {
  const ProceduralScene s = procedural_scene({klass, frames, channels, h, w, seed});
  SensorModel sensor;
  sensor.photons = photons;
  return simulate(test::cpu(), s.frames, microlens_psf(h, w, channels, seed), sensor, seed + 1);
}

pipeline::Result run(const Video& psf, const Video& meas, const pipeline::Options& o) {
  return pipeline::reconstruct(test::cpu(), psf, meas, o);
}

}  // namespace

TEST_CASE("FISTA with space-time TV reaches the minimiser of its problem (a primal-dual solver in double)") {
  const int F = 3, h = 6, w = 7, n = h * w;
  const double lambda = 0.004, mu = 0.7;
  {
    Backend* be = &test::cpu();  // lavapipe's bits are the CPU's but for the FFT (the next test)
    const Video psf = test::random_psf(h, w, 5);
    DiffuserModel A1(*be, psf, 1);
    const std::vector<double> Ad = dense_frame_operator(*be, A1, n);
    // A square moving by a pixel a frame, its measurements with a little noise.
    Rng rng(3);
    std::vector<float> y(size_t(F) * n);
    {
      DiffuserModel A(*be, psf, F);
      Video x(Shape{F, 1, h, w});
      for (int f = 0; f < F; ++f)
        for (int i = 1; i < 4; ++i)
          for (int j = 1 + f; j < 4 + f; ++j) x.at(f, 0, i, j) = 1.f;
      auto xb = be->alloc(x.data.size()), yb = be->alloc(y.size());
      be->upload(*xb, x.data.data());
      A.apply(*xb, *yb);
      be->download(*yb, y.data());
      for (float& v : y) v += rng.uniform(-0.01f, 0.01f);
    }
    const std::vector<double> ref = condat_vu(Ad, y, F, h, w, lambda, mu, 40000);
    DiffuserModel A(*be, psf, F);
    auto yb = be->alloc(y.size());
    be->upload(*yb, y.data());
    FistaConfig cfg;
    cfg.weight = float(lambda);
    cfg.iterations = 3000;
    cfg.prox_iterations = 100;
    cfg.time = TimeTerm{float(mu), true};
    Fista alg(A, *yb, cfg);
    while (!alg.done()) alg.step();
    std::vector<float> xf(y.size());
    be->download(alg.x(), xf.data());
    const std::vector<double> x(xf.begin(), xf.end());
    const double o_ref = objective(Ad, ref, y, F, h, w, lambda, mu), o = objective(Ad, x, y, F, h, w, lambda, mu);
    CHECK(o <= o_ref * (1 + 1e-4));
    double err = 0, mx = 0;
    for (size_t k = 0; k < x.size(); ++k) err = std::max(err, std::fabs(x[k] - ref[k])), mx = std::max(mx, std::fabs(ref[k]));
    CHECK(err < 2e-2 * mx);
    for (double v : x) CHECK(v >= 0);
    // The space-time solution is not the frame-by-frame one: its frames are coupled.
    FistaConfig flat = cfg;
    flat.time.reset();
    Fista f2(A, *yb, flat);
    while (!f2.done()) f2.step();
    std::vector<float> xf2(y.size());
    be->download(f2.x(), xf2.data());
    CHECK(objective(Ad, std::vector<double>(xf2.begin(), xf2.end()), y, F, h, w, lambda, mu) > o * (1 + 1e-3));
  }
}

TEST_CASE("fista-st: a temporal weight of 0 is frame-by-frame FISTA and the time-constant limit averaged FISTA, bit for bit") {
  const Simulation sim = scene("translate", 6, 24, 20, 30, 7);
  pipeline::Options o;
  o.history = false;
  o.fista.tv = 2e-3f;
  o.fista.iters = 40;
  o.method = "fista";
  const pipeline::Result flat = run(sim.psf, sim.sensor.counts, o);
  o.method = "fista-avg";
  const pipeline::Result avg = run(sim.psf, sim.sensor.counts, o);
  o.method = "fista-st";
  for (const char* norm : {"joint", "split"}) {
    CAPTURE(norm);
    o.fista.tv_time_norm = norm;
    o.fista.tv_time = 0.f;
    const pipeline::Result st0 = run(sim.psf, sim.sensor.counts, o);
    CHECK(std::memcmp(st0.frames.data.data(), flat.frames.data.data(), flat.frames.data.size() * sizeof(float)) == 0);
    o.fista.tv_time = float(kTimeConstantMu);
    const pipeline::Result lim = run(sim.psf, sim.sensor.counts, o);
    CHECK(std::memcmp(lim.frames.data.data(), avg.frames.data.data(), avg.frames.data.size() * sizeof(float)) == 0);
    REQUIRE(lim.tv_time);
    CHECK(*lim.tv_time == float(kTimeConstantMu));
    o.fista.tv_time = 1.f;
    const pipeline::Result mid = run(sim.psf, sim.sensor.counts, o);
    double d_flat = 0, d_avg = 0;
    for (size_t k = 0; k < mid.frames.data.size(); ++k)
      d_flat = std::max(d_flat, double(std::fabs(mid.frames.data[k] - flat.frames.data[k]))),
      d_avg = std::max(d_avg, double(std::fabs(mid.frames.data[k] - avg.frames.data[k])));
    CHECK(d_flat > 0);
    CHECK(d_avg > 0);
  }
}

TEST_CASE("fista-st: windows share their overlap, blended as the INR's; colour; the same bits every run") {
  const Simulation sim = scene("rotate", 10, 20, 24, 30, 9, 3);
  Video meas = sim.sensor.counts;
  const float ymax = max_value(meas);
  for (float& v : meas.data) v /= ymax;  // the library's units (run_baseline's input)
  pipeline::BaselineSpec spec;
  spec.method = "fista-st", spec.tv = 2e-3f, spec.tv_time = 0.8f, spec.iters = 30, spec.window = 6, spec.overlap = 2;
  const pipeline::BaselineResult r = pipeline::run_baseline(test::cpu(), sim.psf, meas, spec);
  CHECK(r.batches == 2);  // frames 0-5 and 4-9
  CHECK(r.overlap == 2);
  const pipeline::BaselineResult again = pipeline::run_baseline(test::cpu(), sim.psf, meas, spec);
  CHECK(std::memcmp(r.rec.data.data(), again.rec.data.data(), r.rec.data.size() * sizeof(float)) == 0);
  // Frames 0-3 are the first window's alone, 6-9 the second's, bit for bit; 4-5 their blend.
  pipeline::BaselineSpec one = spec;
  one.window = 0, one.overlap.reset();
  const Video a = pipeline::run_baseline(test::cpu(), sim.psf, meas.frames(0, 6), one).rec;
  const Video b = pipeline::run_baseline(test::cpu(), sim.psf, meas.frames(4, 6), one).rec;
  const size_t fr = size_t(meas.shape.channels) * meas.shape.plane();
  CHECK(std::memcmp(r.rec.data.data(), a.data.data(), 4 * fr * sizeof(float)) == 0);
  CHECK(std::memcmp(r.rec.data.data() + 6 * fr, b.data.data() + 2 * fr, 4 * fr * sizeof(float)) == 0);
  for (int j = 0; j < 2; ++j) {
    const float wgt = pipeline::blend_weight(j, 2);
    size_t off = 0;
    for (size_t k = 0; k < fr; ++k) off += r.rec.data[(4 + j) * fr + k] != a.data[(4 + j) * fr + k] * (1 - wgt) + b.data[j * fr + k] * wgt;
    CHECK(off == 0);
  }
  // Its residual is the blended video's.
  CHECK(r.residual > 0);
  CHECK(r.residual < r.zero_residual);
  // An overlap past half a window is refused before any work.
  pipeline::Options o;
  o.method = "fista-st";
  o.fista.window = 6, o.fista.overlap = 4;
  CHECK_THROWS_AS(pipeline::check_options(o), Error);
}

TEST_CASE("fista-st: its weights from the data, close to averaging for a still scene; bad values refused") {
  pipeline::Options o;
  o.method = "fista-st";
  o.history = false;
  o.fista.iters = 20;
  const Simulation moving = scene("translate", 8, 24, 24, 20, 11);
  const pipeline::Result rm = run(moving.psf, moving.sensor.counts, o);
  REQUIRE(rm.tv_time);
  CHECK(*rm.tv_time == float(kStMuMoving));
  CHECK(rm.tv > 0);
  // A still scene: every frame the same truth.
  Simulation still = moving;
  {
    Video truth = moving.truth;
    for (int f = 1; f < truth.shape.frames; ++f) std::copy(truth.plane(0, 0), truth.plane(0, 0) + truth.shape.plane(), truth.plane(f, 0));
    SensorModel sensor;
    sensor.photons = 20;
    still = simulate(test::cpu(), truth, moving.psf, sensor, 12);
  }
  const pipeline::Result rs = run(still.psf, still.sensor.counts, o);
  REQUIRE(rs.tv_time);
  CHECK(*rs.tv_time == float(kStMuStill));
  for (const char* bad : {"-1", "2e6", "nan"}) {
    pipeline::Options b = o;
    CHECK_THROWS_AS((pipeline::set_option_text(b, "tv_time", bad), pipeline::check_options(b)), Error);
  }
  pipeline::Options b = o;
  b.fista.tv_time_norm = "l1";
  CHECK_THROWS_AS(pipeline::check_options(b), Error);
  b = o;
  b.method = "fista";
  b.fista.tv_time = 1.f;
  CHECK_THROWS_AS(pipeline::check_options(b), Error);  // not an option of frame-by-frame FISTA
}

TEST_CASE("fista-st on lavapipe agrees with the CPU backend (all but the FFT bit for bit)") {
  Backend* vk = test::vulkan();
  if (!vk) return;
  const Simulation sim = scene("deform", 4, 20, 24, 30, 13, 3);
  Video meas = sim.sensor.counts;
  const float ymax = max_value(meas);
  for (float& v : meas.data) v /= ymax;
  pipeline::BaselineSpec spec;
  spec.method = "fista-st", spec.tv = 2e-3f, spec.tv_time = 0.8f, spec.iters = 15;
  const Video c = pipeline::run_baseline(test::cpu(), sim.psf, meas, spec).rec;
  const Video v = pipeline::run_baseline(*vk, sim.psf, meas, spec).rec;
  double err = 0, mx = 0;
  for (size_t k = 0; k < c.data.size(); ++k) err = std::max(err, double(std::fabs(c.data[k] - v.data[k]))), mx = std::max(mx, double(std::fabs(c.data[k])));
  CHECK(err <= 1e-4 * mx);
}
