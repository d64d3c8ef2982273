#pragma once
// Preparing a PSF or measurement as the DiffuserCam tutorial does: background subtraction,
// 2^k box downsampling and normalisation. Pure functions on Video, no I/O.
#include <string>

#include "core/video.hpp"

namespace stinr {

struct Background {
  enum Mode { None, Corner, Value } mode = None;
  float value = 0;
};
// "none" | "corner" (mean of rows 5..14, cols 5..14 of each frame and channel, as the
// tutorial's img[5:15, 5:15]) | a number. Throws BadInput otherwise.
Background parse_background(const std::string& s);
// Subtracts the background and clips at 0. `what` names the data in errors.
void subtract_background(Video& v, const Background& bg, const std::string& what);

// BadInput unless factor is a power of two from 1 to 64; `what` names the data or option.
void check_downsample_factor(int factor, const std::string& what);

// Box-averages factor x factor blocks (factor = 2^k, 1 = unchanged), as repeated 2x2
// averaging; trailing rows/columns that do not fill a block are dropped.
Video downsample(const Video& v, int factor, const std::string& what);

enum class Norm { None, Max, L2, Sum };
Norm parse_norm(const std::string& s);  // "none" | "max" | "l2" | "sum"
// Scales the whole video by one factor (so frames stay comparable) and returns it. An
// all-zero video cannot be normalised: BadInput naming `what`.
float normalise(Video& v, Norm n, const std::string& what);

}  // namespace stinr
