#include "sim/noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "core/format.hpp"

namespace stinr {
uint64_t poisson(Rng& rng, double lambda) {
  if (!(lambda > 0)) return 0;
  if (lambda < 10) {
    // Inversion: walk the CDF until it passes a uniform draw.
    const double u = rng.uniform_open();
    double p = std::exp(-lambda), cdf = p;
    uint64_t k = 0;
    while (u > cdf && k < 1000) {
      ++k;
      p *= lambda / double(k);
      cdf += p;
    }
    return k;
  }
  // PTRS: a transformed-rejection sampler with a hat built from lambda's square root.
  const double sl = std::sqrt(lambda), ll = std::log(lambda);
  const double b = 0.931 + 2.53 * sl, a = -0.059 + 0.02483 * b;
  const double inv_alpha = 1.1239 + 1.1328 / (b - 3.4), vr = 0.9277 - 3.6224 / (b - 2);
  for (;;) {
    const double u = rng.uniform_open() - 0.5, v = rng.uniform_open();
    const double us = 0.5 - std::fabs(u);
    const double k = std::floor((2 * a / us + b) * u + lambda + 0.43);
    if (us >= 0.07 && v <= vr) return uint64_t(k);
    if (k < 0 || (us < 0.013 && v > us)) continue;
    if (std::log(v) + std::log(inv_alpha) - std::log(a / (us * us) + b) <= -lambda + k * ll - std::lgamma(k + 1))
      return uint64_t(k);
  }
}

void check_sensor(const SensorModel& m) {
  if (!(m.photons > 0) || !std::isfinite(m.photons) || m.photons > 1e9)
    bad_input("--photons " + num(m.photons) + ": must be a positive number of photons (up to 1e9)");
  if (!(m.read_noise >= 0) || !std::isfinite(m.read_noise))
    bad_input("--read-noise " + num(m.read_noise) + ": must be >= 0 photo-electrons");
  if (m.bits < 8 || m.bits > 16) bad_input("--bits " + std::to_string(m.bits) + ": must be 8..16");
  if (!(m.full_well >= 0) || !std::isfinite(m.full_well) || m.full_well > 1e9)
    bad_input("--full-well " + num(m.full_well) + ": must be a number of photons up to 1e9 (0: above the brightest pixel)");
}

SensorOutput simulate_sensor(const Video& clean, const SensorModel& m, uint64_t seed) {
  check_sensor(m);
  double mx = 0;
  for (float v : clean.data) {
    if (!(v >= 0)) bad_input("sensor model: the noiseless measurement has a negative or NaN value");
    mx = std::max(mx, double(v));
  }
  if (!(mx > 0)) bad_input("sensor model: the noiseless measurement is all zero");
  SensorOutput out;
  out.photon_scale = m.photons / mx;
  // Full scale 5 standard deviations above the brightest mean, so noise is (almost) never
  // clipped: photons + 5 sqrt(photons + read_noise^2).
  const double full = double((1u << m.bits) - 1);
  const double well = m.full_well > 0 ? m.full_well : m.photons + 5 * std::sqrt(m.photons + m.read_noise * m.read_noise);
  out.dn_per_photon = full / well;
  out.counts = Video(clean.shape);
  out.counts.full_scale = float(full);
  Rng rng(seed);
  for (size_t i = 0; i < clean.data.size(); ++i) {
    double e = double(poisson(rng, double(clean.data[i]) * out.photon_scale));
    if (m.read_noise > 0) e += m.read_noise * rng.normal();
    out.counts.data[i] = float(std::clamp(std::round(e * out.dn_per_photon), 0.0, full));
  }
  return out;
}

}  // namespace stinr
