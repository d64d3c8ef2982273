// The sensor model: Poisson statistics, photon scale, quantisation, determinism, bad values.
#include <cmath>

#include "core/error.hpp"
#include "helpers.hpp"
#include "sim/noise.hpp"

using namespace stinr;

TEST_CASE("Poisson draws have mean and variance equal to lambda") {
  // n = 200000 draws; the sample mean's standard error is sqrt(lambda / n) and the sample
  // variance's about lambda sqrt(2 / n) (plus a lambda^(1/2) term): 5 standard errors each.
  const int n = 200000;
  for (double lambda : {0.3, 4.0, 9.9, 10.0, 50.0, 1000.0}) {
    CAPTURE(lambda);
    Rng rng(42);
    double s = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
      const double k = double(poisson(rng, lambda));
      s += k;
      s2 += k * k;
    }
    const double mean = s / n, var = s2 / n - mean * mean;
    CHECK(std::fabs(mean - lambda) < 5 * std::sqrt(lambda / n));
    CHECK(std::fabs(var - lambda) < 5 * (lambda * std::sqrt(2.0 / n) + std::sqrt(lambda / n)));
  }
  Rng rng(1);
  CHECK(poisson(rng, 0.0) == 0);
}

TEST_CASE("the photon scale and the digital numbers follow the model") {
  Video clean(Shape{2, 1, 30, 40});
  for (size_t i = 0; i < clean.data.size(); ++i) clean.data[i] = float(i % 97) / 96.f * 0.2f;  // max 0.2
  const SensorModel m{50, 0, 16};
  const SensorOutput out = simulate_sensor(clean, m, 7);
  CHECK(out.photon_scale == doctest::Approx(50 / 0.2));
  CHECK(out.dn_per_photon == doctest::Approx(65535.0 / (50 + 5 * std::sqrt(50.0))));
  // Counts are integers times dn_per_photon (no read noise), within [0, 65535].
  double mean_photons = 0, expect = 0;
  for (size_t i = 0; i < clean.data.size(); ++i) {
    const double photons = out.counts.data[i] / out.dn_per_photon;
    CHECK(std::fabs(photons - std::round(photons)) < 1e-3);
    mean_photons += photons;
    expect += clean.data[i] * out.photon_scale;
  }
  CHECK(mean_photons == doctest::Approx(expect).epsilon(0.02));
  // Same seed, same bits; another seed, other noise.
  CHECK(simulate_sensor(clean, m, 7).counts.data == out.counts.data);
  CHECK(simulate_sensor(clean, m, 8).counts.data != out.counts.data);
}

TEST_CASE("read noise adds its variance; quantisation clips at full scale") {
  Video flat(Shape{1, 1, 100, 100}, 1.f);
  const SensorOutput a = simulate_sensor(flat, {100, 5, 16}, 3);
  double s = 0, s2 = 0;
  for (float v : a.counts.data) {
    const double p = v / a.dn_per_photon;
    s += p;
    s2 += p * p;
  }
  const double n = double(a.counts.data.size()), mean = s / n, var = s2 / n - mean * mean;
  CHECK(mean == doctest::Approx(100).epsilon(0.01));
  CHECK(var == doctest::Approx(100 + 25).epsilon(0.1));  // Poisson 100 + read 5^2
  const SensorOutput b = simulate_sensor(flat, {100, 0, 8}, 3);
  for (float v : b.counts.data) CHECK(v <= 255.f);
}

TEST_CASE("bad sensor values are rejected by name") {
  Video clean(Shape{1, 1, 4, 4}, 1.f);
  for (SensorModel m : {SensorModel{0, 0, 16}, SensorModel{-5, 0, 16}, SensorModel{10, -1, 16}, SensorModel{10, 0, 4}}) {
    CHECK_THROWS_AS(simulate_sensor(clean, m, 1), Error);
  }
  CHECK_THROWS_AS(simulate_sensor(Video(Shape{1, 1, 4, 4}), {10, 0, 16}, 1), Error);  // all zero
}
