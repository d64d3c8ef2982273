#pragma once
// The sensor model for simulated measurements: scale the noiseless measurement so its largest
// value is `photons`, draw Poisson photon counts, add Gaussian read noise (in photo-electrons),
// then quantise to `bits` with full scale at `full_well` photons, by default photons + 5
// sqrt(photons + read_noise^2), five standard deviations above the brightest mean (values
// clipped to [0, 2^bits - 1]).
#include <cstdint>

#include "core/rng.hpp"
#include "core/video.hpp"

namespace stinr {

struct SensorModel {
  double photons = 1000;   // the largest noiseless value, in photons (> 0)
  double read_noise = 0;   // standard deviation of Gaussian read noise, photo-electrons (>= 0)
  int bits = 16;           // ADC bit depth, 8..16
  // Photons at the ADC's full scale (the full-well capacity); brighter pixels saturate. 0: the
  // default, five standard deviations above the brightest mean (saturation almost never).
  double full_well = 0;
};

struct SensorOutput {
  Video counts;            // digital numbers, integers in [0, 2^bits - 1], as float
  double photon_scale = 0; // photons per unit of the noiseless input
  double dn_per_photon = 0;
};

// A Poisson variate with mean lambda >= 0: inversion for lambda < 10, Hoermann's transformed
// rejection (PTRS, 1993) above. Deterministic for a given Rng state.
uint64_t poisson(Rng& rng, double lambda);

// BadInput naming the value when the model is out of range.
void check_sensor(const SensorModel& m);

// Checks the model and applies it; `clean` must be >= 0 with a positive maximum.
SensorOutput simulate_sensor(const Video& clean, const SensorModel& m, uint64_t seed);

}  // namespace stinr
