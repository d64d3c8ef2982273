#pragma once
// Built-in data, so the demo runs from a fresh clone with no files.
#include <cstdint>

#include "core/video.hpp"

namespace stinr {

// A caustic PSF by thin-element ray optics: a smooth random diffuser surface h (seeded white
// noise smoothed to a correlation length of ~2.5% of the field) deflects each ray through a
// square aperture (the central 70%) to r + k grad(h); the rays, 16 per sensor pixel, are
// splatted bilinearly onto the sensor. The folds of that map are the bright lines of a
// DiffuserCam caustic. k puts the 99th-percentile curvature 3x past the first fold.
// Normalised to sum 1; `channels` identical planes.
Video synthetic_psf(int height, int width, int channels, uint64_t seed);

// A test chart: discs, a ring and bars of different contrast on black, values in [0, 1].
Video test_chart(int height, int width, int channels);

}  // namespace stinr
