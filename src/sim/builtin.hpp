#pragma once
// Built-in data, so the demo runs from a fresh clone with no files.
#include <cstdint>

#include "core/video.hpp"

namespace stinr {

// A caustic PSF: the far-field intensity |F{a . exp(i phi)}|^2 of a circular aperture a behind
// a smooth random phase screen phi (a sum of seeded Gaussian bumps, peak phase ~ 40 rad, bump
// radius ~ H/10). Steep, smooth phase bends rays into the bright folded lines of a caustic,
// as a DiffuserCam diffuser does. Normalised to sum 1, centred, `channels` identical planes.
Video synthetic_psf(int height, int width, int channels, uint64_t seed);

// A test chart: discs, a ring and bars of different contrast on black, values in [0, 1].
Video test_chart(int height, int width, int channels);

}  // namespace stinr
