// The plan (src/plan): its noise estimate recovers the photon level of Poisson frames, and its
// choices change with the data: static vs moving, mono vs RGB, 10 vs 1000 photons, size.
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"
#include "plan/plan.hpp"
#include "sim/noise.hpp"

using namespace stinr;

namespace {

// F frames of a smooth caustic-like pattern (a sum of cosines) whose brightest value is
// `photons`, shifted by `shift` pixels per frame, as Poisson counts times a gain of 7.
Video frames(int F, int C, int H, int W, double photons, double shift, uint64_t seed) {
  Video v(Shape{F, C, H, W});
  Rng rng(seed);
  for (int f = 0; f < F; ++f)
    for (int c = 0; c < C; ++c)
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          const double u = x + shift * f;
          const double clean = 0.55 + 0.25 * std::cos(0.31 * u + 0.2 * c) * std::cos(0.23 * y) + 0.2 * std::cos(0.07 * (u + y));
          v.at(f, c, y, x) = float(7.0 * double(poisson(rng, photons * clean)));
        }
  return v;
}

bool has(const Plan& p, const std::string& s) {
  for (const auto& r : p.reasons)
    if (r.find(s) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("the plan's noise estimate recovers the photon level of Poisson frames") {
  for (double photons : {10.0, 50.0, 1000.0}) {
    CAPTURE(photons);
    const NoiseStats n = measure_noise(frames(12, 1, 64, 64, photons, 0, 3));
    CHECK(n.gain == doctest::Approx(7.0).epsilon(0.3));     // the gain of 7 per photon
    CHECK(n.photons == doctest::Approx(photons).epsilon(0.3));
    CHECK(n.motion_ratio == doctest::Approx(1.0).epsilon(0.2));  // static: the noise alone
    CHECK(std::fabs(n.motion_z) < kMotionZ);                     // within its own spread
  }
  // One frame: the spatial estimate alone.
  const NoiseStats one = measure_noise(frames(1, 1, 64, 64, 200, 0, 5));
  CHECK(one.gain_temporal == 0);
  CHECK(one.photons == doctest::Approx(200).epsilon(0.3));
}

TEST_CASE("the plan changes with the data: static vs moving, mono vs RGB, noise, size") {
  const Plan still = make_plan(frames(12, 1, 64, 64, 1000, 0, 1));
  const Plan moving = make_plan(frames(12, 1, 64, 64, 1000, 0.5, 1));
  CHECK_FALSE(still.motion);
  CHECK(has(still, "static"));
  CHECK(moving.motion);
  CHECK(moving.noise.motion_z > 10 * kMotionZ);
  CHECK(std::fabs(still.noise.motion_z) < kMotionZ);
  CHECK(std::fabs(still.noise.pair_z) < kMotionZ);
  CHECK(plan_config(still).motion == false);
  CHECK(plan_config(moving).motion == true);
  // The solver: a static scene by space-time TV close to one image; bright moving frames alone;
  // the INR for dim moving ones, started from space-time TV's frames at the moving weights.
  CHECK(still.solver == "fista-st");
  CHECK(still.st.tv_time == float(kStMuStill));
  CHECK(still.warm_start_solver == "fista");
  CHECK(moving.solver == "fista");
  CHECK(moving.st.tv_time == float(kStMuBright));
  const Plan dim_moving = make_plan(frames(12, 1, 64, 64, 50, 0.5, 1));
  CHECK(dim_moving.solver == "inr");
  CHECK(dim_moving.warm_start_solver == "fista-st");
  CHECK(dim_moving.st.tv_time == float(kStMuMoving));
  CHECK(dim_moving.st.tv == doctest::Approx(kStTvFactor * fista_tv_rule(dim_moving.noise.photons)));
  // Colour: the output channels follow the measurements.
  CHECK(make_plan(frames(4, 3, 32, 32, 100, 0, 2)).channels == 3);
  CHECK(still.channels == 1);
  // Noise: fewer photons, a coarser encoding and no wider Object MLP.
  const Plan dark = make_plan(frames(12, 1, 64, 64, 10, 0.5, 1));
  CHECK(dark.enc_max_freq < moving.enc_max_freq);
  CHECK(dark.object_width <= moving.object_width);
  // Size: never finer than a quarter of the smaller side.
  const Plan tiny = make_plan(frames(12, 1, 16, 24, 1000, 0.5, 1));
  CHECK(tiny.enc_max_freq <= 4);
  // One frame: nothing to move.
  CHECK_FALSE(make_plan(frames(1, 1, 32, 32, 100, 0, 2)).motion);
  // The window: every frame up to 25.
  CHECK(moving.window == 12);
  CHECK(make_plan(frames(40, 1, 16, 16, 100, 0.5, 1)).window == 25);
}

TEST_CASE("the plan refuses measurements with no signal") {
  Video zero(Shape{3, 1, 16, 16});
  CHECK_THROWS_AS(make_plan(zero), Error);
}

TEST_CASE("the plan refuses frames too small to measure and saturated counts the video cannot hold") {
  const Video v = frames(3, 1, 16, 16, 100, 0, 1);
  CHECK_NOTHROW(make_plan(v, 0));
  CHECK_NOTHROW(make_plan(v, long(v.data.size())));
  CHECK_THROWS_WITH(make_plan(v, -1), doctest::Contains("saturated -1: must be a count"));
  CHECK_THROWS_WITH(make_plan(v, long(v.data.size()) + 1), doctest::Contains("must be a count"));
  CHECK_THROWS_WITH(make_plan(frames(3, 1, 2, 2, 100, 0, 1)), doctest::Contains("frames of at least 4x4 pixels; these are 2x2"));
  CHECK_THROWS_WITH(make_plan(frames(3, 1, 3, 64, 100, 0, 1)), doctest::Contains("these are 3x64"));
  CHECK_NOTHROW(make_plan(frames(12, 1, 4, 4, 5000, 0, 1)));
}

TEST_CASE("the plan at the photon extremes: 1 and 1e5 photons per frame") {
  const Plan dim = make_plan(frames(12, 1, 48, 48, 1, 0.5, 4));
  CHECK(std::isfinite(dim.noise.photons));
  CHECK(dim.noise.photons > 0.3);
  CHECK(dim.noise.photons < 3);
  CHECK(dim.enc_max_freq == 4);  // the coarsest encoding for the fewest photons
  // Bright and moving: signal dominates both noise estimates (the pattern's own fine detail, and
  // its motion), so the photons are underestimated (about 1.7e4 here), but far above every
  // threshold the plan uses: the same choices.
  const Plan bright = make_plan(frames(12, 1, 48, 48, 1e5, 0.5, 4));
  CHECK(bright.noise.photons > 1e4);
  CHECK(bright.solver == "fista");
  CHECK(bright.enc_max_freq == 8);  // a quarter of the 48-pixel side caps it
  // Bright and still: consecutive frames differ by noise alone, so the estimate holds.
  CHECK(make_plan(frames(12, 1, 48, 48, 1e5, 0, 4)).noise.photons == doctest::Approx(1e5).epsilon(0.3));
  CHECK(bright.tv > 0);
  CHECK(bright.tv < dim.tv + 1e-9f);
}

TEST_CASE("the plan and the INR refuse frames the INR cannot run, with what would fit") {
  // The INR takes at most kInrMaxPixels a frame.
  try {
    check_inr_fits(Shape{3, 1, 600, 600});
    FAIL("600x600 should be refused");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::BadInput);
    CHECK(std::string(e.what()).find("these are 600x600: --downsample 2 fits") != std::string::npos);
  }
  // And at least 8x8.
  try {
    check_inr_fits(Shape{12, 1, 6, 7});
    FAIL("6x7 should be refused");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("needs frames of at least 8x8 pixels; these are 6x7") != std::string::npos);
  }
  CHECK_NOTHROW(check_inr_fits(Shape{12, 1, 8, 8}));
  // The plan refuses them where it needs the INR (dim and moving), not where its solver is a
  // baseline: bright moving frames go frame by frame, still ones by space-time TV, on any size.
  CHECK_THROWS_AS(make_plan(frames(3, 1, 600, 600, 20, 2, 7)), Error);
  CHECK_THROWS_AS(make_plan(frames(12, 1, 6, 7, 90, 1, 7)), Error);
  CHECK(make_plan(frames(12, 1, 6, 7, 5000, 2, 7)).solver == "fista");
  CHECK(make_plan(frames(12, 1, 6, 7, 90, 0, 7)).solver == "fista-st");
}

TEST_CASE("the plan at the size and length extremes: 8x8 and 1024x1024 frames, 1 frame, more frames than a window") {
  // 8x8, dim and moving: the smallest frames the INR takes.
  const Plan tiny = make_plan(frames(12, 1, 8, 8, 20, 1, 3));
  CHECK(tiny.enc_max_freq <= 2);  // a quarter of the 8-pixel side caps the encoding
  // 1024x1024, dim and moving: refused before any work, naming the downsampling that fits
  // (512x512 is still 4 pixels above the INR's limit, so 4).
  try {
    make_plan(frames(3, 1, 1024, 1024, 20, 2, 7));
    FAIL("1024x1024 should be refused");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::BadInput);
    CHECK(std::string(e.what()).find("these are 1024x1024: --downsample 4 fits") != std::string::npos);
  }
  // One frame: nothing moves.
  const Plan one = make_plan(frames(1, 1, 32, 32, 20, 0, 5));
  CHECK(!one.motion);
  CHECK(one.window == 1);
  CHECK(has(one, "one frame"));
  // 40 frames: windows of 25 (the paper's longest video), the rest in a second window.
  const Plan many = make_plan(frames(40, 1, 32, 32, 20, 1, 5));
  CHECK(many.window == 25);
}

TEST_CASE("the motion tests' z-scores are calibrated: about N(0, 1) on still Poisson frames") {
  // 40 still videos (seeds), 10 and 1000 photons, 6 and 12 frames: the z-scores' mean near 0,
  // their spread near 1 (the dispersion the plan's threshold kMotionZ assumes), and no false alarm.
  for (auto [photons, F] : {std::pair{10.0, 12}, {1000.0, 12}, {50.0, 6}}) {
    CAPTURE(photons);
    CAPTURE(F);
    double sum[2] = {}, sq[2] = {}, top = 0;
    const int n = 40;
    for (int k = 0; k < n; ++k) {
      const NoiseStats s = measure_noise(frames(F, 1, 48, 64, photons, 0, 100 + uint64_t(k)));
      const double z[2] = {s.motion_z, s.pair_z};
      for (int i = 0; i < 2; ++i) sum[i] += z[i], sq[i] += z[i] * z[i], top = std::max(top, z[i]);
    }
    for (int i = 0; i < 2; ++i) {
      const double mean = sum[i] / n, sd = std::sqrt(std::max(0.0, sq[i] / n - mean * mean));
      MESSAGE(std::string(i ? "pair" : "thirds") << " z at " << photons << " photons, " << F << " frames: mean " << mean << ", sd " << sd);
      // The pair test's spatial noise estimate takes in some signal where photons are many, which
      // biases its z down (towards calling a scene still), never up.
      CHECK(mean < 0.6);
      if (i == 0 || photons < 100) CHECK(mean > -0.6);
      CHECK(sd > 0.5);
      CHECK(sd < 1.6);
    }
    CHECK(top < kMotionZ);
  }
  // A shift of a tenth of a pixel a frame is already many standard deviations at 1000 photons.
  CHECK(measure_noise(frames(12, 1, 48, 64, 1000, 0.1, 7)).motion_z > 2 * kMotionZ);
}
