// Simulation: the manifest's photon scale matches the data; mismatched inputs are refused.
#include <cmath>

#include "core/error.hpp"
#include "helpers.hpp"
#include "sim/builtin.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

using namespace stinr;

TEST_CASE("every built-in scene renders in [0, 1], seeded, and moves where it should") {
  for (const auto& name : scene_names())
    for (int ch : {1, 3}) {
      CAPTURE(name);
      const Video v = render_scene(name, 4, ch, 48, 64, 5);
      REQUIRE(v.shape == Shape{4, ch, 48, 64});
      float mx = 0;
      for (float x : v.data) {
        REQUIRE(x >= 0.f);
        REQUIRE(x <= 1.f);
        mx = std::max(mx, x);
      }
      CHECK(mx > 0.3f);
      CHECK(render_scene(name, 4, ch, 48, 64, 5).data == v.data);  // same seed, same bits
      double change = 0;
      for (size_t i = 0; i < v.shape.plane() * size_t(ch); ++i) change += std::fabs(v.plane(3, 0)[i] - v.plane(0, 0)[i]);
      if (name == "static" || name == "still") CHECK(change == 0);
      else CHECK(change > 10);
    }
  CHECK_THROWS_AS(render_scene("nosuch", 2, 1, 32, 32, 1), Error);
  CHECK_THROWS_AS(render_scene("hydra", 0, 1, 32, 32, 1), Error);
  CHECK_THROWS_AS(render_scene("hydra", 2, 2, 32, 32, 1), Error);
}

TEST_CASE("the manifest's photon scale matches the simulated data") {
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    const Video truth = render_scene("hydra", 3, 1, 40, 48, 2);
    const Simulation s = simulate(*be, truth, synthetic_psf(40, 48, 1, 2), {200, 0, 16}, 9);
    double clean_max = 0, photons = 0, expected = 0;
    for (size_t i = 0; i < s.clean.data.size(); ++i) {
      clean_max = std::max(clean_max, double(s.clean.data[i]));
      photons += s.sensor.counts.data[i] / s.sensor.dn_per_photon;
      expected += s.clean.data[i] * s.sensor.photon_scale;
    }
    CHECK(clean_max * s.sensor.photon_scale == doctest::Approx(200));  // brightest noiseless pixel = photons
    CHECK(photons == doctest::Approx(expected).epsilon(5 / std::sqrt(expected)));  // Poisson total within 5 sigma
    CHECK(s.manifest.dump().find("\"photon_scale\"") != std::string::npos);
  }
}

TEST_CASE("simulation refuses a PSF that does not fit the scene") {
  const Video truth = render_scene("duck", 2, 1, 32, 32, 1);
  CHECK_THROWS_AS(simulate(test::cpu(), truth, synthetic_psf(32, 40, 1, 1), {50, 0, 16}, 1), Error);
  const Video rgb = synthetic_psf(32, 32, 3, 1);
  CHECK_THROWS_AS(simulate(test::cpu(), truth, rgb, {50, 0, 16}, 1), Error);
  const Simulation s = simulate(test::cpu(), render_scene("duck", 2, 3, 32, 32, 1), synthetic_psf(32, 32, 1, 1), {50, 0, 16}, 1);
  CHECK(s.psf.shape.channels == 3);  // a mono PSF serves all three channels
}

TEST_CASE("the microlens PSF: normalised, seeded, structured, chromatic") {
  const Video p = microlens_psf(64, 80, 3, 4);
  REQUIRE(p.shape == Shape{1, 3, 64, 80});
  for (int c = 0; c < 3; ++c) {
    double sum = 0, mx = 0;
    for (size_t i = 0; i < p.shape.plane(); ++i) {
      REQUIRE(p.plane(0, c)[i] >= 0.f);
      sum += p.plane(0, c)[i];
      mx = std::max(mx, double(p.plane(0, c)[i]));
    }
    CHECK(sum == doctest::Approx(1.0).epsilon(1e-5));
    CHECK(mx * double(p.shape.plane()) > 20);  // focused light: far from a flat field
  }
  CHECK(microlens_psf(64, 80, 3, 4).data == p.data);
  CHECK(microlens_psf(64, 80, 3, 5).data != p.data);
  CHECK(std::vector<float>(p.plane(0, 0), p.plane(0, 0) + p.shape.plane()) !=
        std::vector<float>(p.plane(0, 2), p.plane(0, 2) + p.shape.plane()));  // red focuses unlike blue
}
