// The scene benchmark's parts without I/O (src/quality/): its cases (two disjoint splits, every
// class, photon level and PSF, sizes in range), its scores against a known truth, and the
// held-out choice of FISTA-TV's weight the plan's FISTA solvers use (src/pipeline/tv_choice).
#include <cmath>
#include <set>

#include "core/error.hpp"
#include "helpers.hpp"
#include "pipeline/reconstruct.hpp"
#include "pipeline/tv_choice.hpp"
#include "quality/cases.hpp"
#include "quality/score.hpp"
#include "sim/optics.hpp"
#include "sim/procedural.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

using namespace stinr;

TEST_CASE("bench cases: two splits of disjoint seeds, every class x photons x PSF, sizes in range") {
  std::set<uint64_t> seeds;
  std::set<std::string> ids;
  for (const std::string& split : quality::bench_splits()) {
    const std::vector<quality::BenchCase> cs = quality::bench_cases(split);
    CHECK(cs.size() == 6 * quality::bench_photons().size() * quality::bench_psfs().size());
    std::set<std::string> combos;
    int standard = 0, square = 0, colour = 0;
    for (const quality::BenchCase& c : cs) {
      CAPTURE(c.id);
      CHECK(c.split == split);
      CHECK(seeds.insert(c.seed).second);  // no seed in both splits, none twice
      CHECK(ids.insert(c.id).second);
      combos.insert(c.klass + "/" + std::to_string(int(c.photons)) + "/" + c.psf);
      CHECK(c.height >= 48);
      CHECK(c.width >= 48);
      CHECK(c.height <= 160);
      CHECK(c.width <= 160);
      CHECK(c.frames >= 8);
      CHECK(c.frames <= 25);
      CHECK((c.channels == 1 || c.channels == 3));
      standard += c.standard(), square += c.height == c.width, colour += c.channels == 3;
    }
    CHECK(combos.size() == cs.size());
    CHECK(standard >= int(cs.size()) / 4);  // about a third at 72 x 96 x 12
    CHECK(square == 0);
    CHECK(colour > 0);
    CHECK(colour < int(cs.size()));
    CHECK(quality::bench_cases(split).front().seed == cs.front().seed);  // fixed, not drawn per run
  }
  CHECK_THROWS_AS(quality::bench_cases("train"), Error);
  CHECK_THROWS_AS(quality::real_psf_factor("real5"), Error);
  CHECK(quality::real_psf_factor("microlens") == 0);
  CHECK(quality::real_psf_factor("real16") == 16);
}

TEST_CASE("scores: a perfect reconstruction and the true motion score perfectly; no motion scores the motion") {
  const ProceduralScene s = procedural_scene({"translate", 6, 1, 40, 56, 3});
  Video rec = s.frames;
  for (float& v : rec.data) v *= 2.f;  // the scale fit removes a global factor
  const quality::Quality q = quality::quality_of(s.frames, rec);
  CHECK(q.psnr > 60);
  CHECK(q.ssim > 0.999);
  CHECK(q.moving_px > 0);
  CHECK(q.psnr_moving > 60);

  const quality::MotionQuality exact = quality::motion_quality(s.motion, s.motion, s.frames);
  CHECK(exact.moving_px > 0);
  CHECK(exact.epe_moving < 1e-3);
  CHECK(exact.zero_moving > 1);  // the object moves: no motion is far off
  CHECK(exact.tracks > 0);
  CHECK(exact.accel == doctest::Approx(exact.accel_true).epsilon(1e-3));
  const quality::MotionQuality none = quality::motion_quality(Video(s.motion.shape), s.motion, s.frames);
  CHECK(none.epe_moving == doctest::Approx(exact.zero_moving));
  CHECK(none.epe_still == 0);
  CHECK_THROWS_AS(quality::motion_quality(Video(Shape{6, 2, 40, 55}), s.motion, s.frames), Error);
}

TEST_CASE("the TV weight's refinement: the held-out errors' parabola, a quarter decade at most, ends kept") {
  pipeline::TvChoice c;
  c.candidates = {1e-4f, float(1e-4 * std::sqrt(10.0)), 1e-3f};
  auto refined = [&](std::vector<double> e, float best) {
    c.held_out = e, c.best_candidate = best;
    pipeline::refine_tv_choice(c);
    return double(c.tv);
  };
  // A parabola in log weight with its vertex a tenth of a decade above the middle candidate.
  auto par = [](double x) { return 1.0 + (x - 0.1) * (x - 0.1); };
  const double r = refined({par(-0.5), par(0), par(0.5)}, c.candidates[1]);
  CHECK(r == doctest::Approx(c.candidates[1] * std::pow(10.0, 0.1)).epsilon(1e-5));
  CHECK(refined({2, 1, 2}, c.candidates[1]) == doctest::Approx(c.candidates[1]));  // symmetric: the middle
  CHECK(refined({1, 1, 3}, c.candidates[1]) == doctest::Approx(c.candidates[1] * std::pow(10.0, -0.25)).epsilon(1e-5));  // a quarter decade
  CHECK(refined({1, 2, 3}, c.candidates[0]) == c.candidates[0]);  // an end: kept
  CHECK(refined({3, 2, 1}, c.candidates[2]) == c.candidates[2]);
  CHECK(refined({1, 1, 1}, c.candidates[1]) == c.candidates[1]);  // flat: no parabola
}

TEST_CASE("the TV weight by held-out pixels: candidates around the centre, seeded, and never an over-smoothing one") {
  Backend& be = test::cpu();
  const ProceduralScene s = procedural_scene({"still", 6, 1, 40, 56, 4});
  SensorModel sensor;
  sensor.photons = 200;
  const Simulation sim = simulate(be, s.frames, microlens_psf(40, 56, 1, 4), sensor, 5);
  Video meas = sim.sensor.counts;
  const float top = max_value(meas);
  for (float& v : meas.data) v /= top;
  const pipeline::TvChoice c = pipeline::choose_tv(be, sim.psf, meas, "fista-avg", 1e-3f, pipeline::kTvChoiceMaxIters);
  const size_t n = 2 * pipeline::kTvChoiceSteps + 1;
  REQUIRE(c.candidates.size() == n);
  REQUIRE(c.held_out.size() == n);
  for (size_t i = 0; i < n; ++i) {
    CHECK(c.candidates[i] == doctest::Approx(1e-3 * std::pow(10.0, 0.5 * (double(i) - pipeline::kTvChoiceSteps))).epsilon(1e-5));
    CHECK(std::isfinite(c.held_out[i]));
    CHECK(c.held_out[i] > 0);
  }
  size_t k = 0;
  for (size_t i = 1; i < n; ++i)
    if (c.held_out[i] < c.held_out[k]) k = i;
  CHECK(c.best_candidate == c.candidates[k]);  // the best prediction of the held-out values wins
  // ... refined to the parabola's vertex through its neighbours' errors when it is an inner one.
  if (k > 0 && k + 1 < n) {
    const double em = c.held_out[k - 1], e0 = c.held_out[k], ep = c.held_out[k + 1];
    const double d = 0.5 * (em - ep) / (em - 2 * e0 + ep);
    CHECK(c.tv == doctest::Approx(c.candidates[k] * std::pow(10.0, 0.5 * d)).epsilon(1e-5));
  } else {
    CHECK(c.tv == c.best_candidate);
  }
  CHECK(c.tv >= c.candidates.front() * 0.99f);
  CHECK(c.tv <= c.candidates.back() * 1.01f);
  const pipeline::TvChoice again = pipeline::choose_tv(be, sim.psf, meas, "fista-avg", 1e-3f, pipeline::kTvChoiceMaxIters);
  CHECK(again.held_out == c.held_out);  // same seed, same bits
  // Centred far above any sensible weight (the image flattened): the held-out values say so and
  // the smallest candidate wins.
  const pipeline::TvChoice high = pipeline::choose_tv(be, sim.psf, meas, "fista-avg", 0.1f, pipeline::kTvChoiceMaxIters);
  CHECK(high.tv == high.candidates.front());  // an end of the range: not refined
  CHECK(high.held_out.back() > high.held_out.front());
  CHECK_THROWS_AS(pipeline::choose_tv(be, sim.psf, meas, "fista-avg", 1e-3f, 0), Error);
}

TEST_CASE("one unit: every method's frames are the scene in the measurements' unit (A x = y, the PSF at sum 1)") {
  // A still, bright scene: a PSF at sum 1 keeps the light, so each method's total is the
  // truth's times the simulation's counts per unit of truth, whatever the method's own bias
  // (TV, Wiener's lambda, a network's early stop blur it but keep its total).
  const int N = 32;
  SensorModel sensor;
  sensor.photons = 2000;
  const Simulation sim = simulate(test::cpu(), render_scene("static", 2, 1, N, N, 3), microlens_psf(N, N, 1, 3, MicrolensMask{}),
                                  sensor, 4);
  const double expected = sim.sensor.photon_scale * sim.sensor.dn_per_photon;  // counts per unit of truth
  REQUIRE(expected > 0);
  double truth_sum = 0;
  for (float v : sim.truth.data) truth_sum += v;
  for (const std::string method : {"fista", "fista-avg", "admm", "wiener", "udn", "inr"}) {
    CAPTURE(method);
    pipeline::Options o;
    o.method = method;
    o.history = false;
    if (o.method == "udn") o.udn.iters = 300;
    if (o.method == "inr") o.inr.preset = "tiny", o.inr.iters = 400;
    const pipeline::Result r = pipeline::reconstruct(test::cpu(), sim.psf, sim.sensor.counts, o);
    double sum = 0;
    for (float v : r.frames.data) sum += v;
    const double ratio = sum / (truth_sum * expected);  // measured 1.000-1.107
    CHECK(ratio > 0.85);
    CHECK(ratio < 1.15);
  }
}
