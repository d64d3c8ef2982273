#pragma once
// A physically simulated PSF: a random microlens phase mask (lenslets with random centres and
// focal lengths, each pixel belonging to its nearest centre) illuminated by a unit plane wave
// from a point at infinity, propagated to the sensor by the angular-spectrum method,
// intensity |U|^2 on the sensor. Scalar, monochromatic per channel, thin mask.
#include <cstdint>

#include "core/video.hpp"

namespace stinr {

struct MicrolensMask {
  double wavelength_um[3] = {0.61, 0.55, 0.47};  // R, G, B; a mono PSF uses G
  double pitch_um = 2.0;       // sensor pixel pitch, also the mask's sampling
  double distance_mm = 1.0;    // mask to sensor
  double focal_min_mm = 0.8;   // lenslet focal lengths, uniform in [min, max]
  double focal_max_mm = 1.6;
  double lenslet_px = 24;      // mean lenslet spacing in sensor pixels
};

// H x W PSF (the mask covers the sensor; the field is computed on a zero-padded grid of
// fft_size(2H) x fft_size(2W) so nothing wraps), sum 1 per channel. Seeded.
Video microlens_psf(int height, int width, int channels, uint64_t seed, const MicrolensMask& m = {});

}  // namespace stinr
