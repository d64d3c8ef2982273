#pragma once
// Preparing a PSF or measurement as the DiffuserCam tutorial and LenslessPiCam do: background
// subtraction (a value, a region's mean, a dark frame), channel order, flips, box downsampling
// by any integer factor and normalisation. Pure functions on Video, no I/O.
#include <string>

#include "core/video.hpp"

namespace stinr {

struct Background {
  enum Mode { None, Region, Value } mode = None;
  float value = 0;
  int r0 = 5, r1 = 15, c0 = 5, c1 = 15;  // Region: rows [r0, r1), columns [c0, c1)
};
// "none" | "corner" (the mean of rows 5..14, cols 5..14 of each frame and channel, as the
// tutorial's img[5:15, 5:15]) | a number. Throws BadInput otherwise.
Background parse_background(const std::string& s, const std::string& name = "--bg");  // name: in messages
// The mean of rows [r0, r1) and columns [c0, c1) of each frame and channel. BadInput unless
// 0 <= r0 < r1 and 0 <= c0 < c1 (the image size is checked when it is used).
Background region_background(int r0, int r1, int c0, int c1, const std::string& name = "--bg-region");
// Subtracts the background and clips at 0. `what` names the data in errors.
void subtract_background(Video& v, const Background& bg, const std::string& what);
// Subtracts a dark frame (one frame of v's channels, height and width) from every frame and
// clips at 0. BadInput naming `what` and `dark_what` when the shapes differ.
void subtract_frame(Video& v, const Video& dark, const std::string& what, const std::string& dark_what);

// Mirror images: ud (rows reversed), lr (columns reversed) or both.
enum class Flip { None, UpDown, LeftRight, Both };
Flip parse_flip(const std::string& s, const std::string& name = "--flip");  // "none" | "ud" | "lr" | "both"; BadInput otherwise
Video flip(const Video& v, Flip f);
// BGR to RGB (or back): the channel order reversed; 1-channel data unchanged.
Video reverse_channels(const Video& v);

// Raw frames as the Raspberry Pi's CSI-2 receiver packs them (libcamera's SRGGB10_CSI2P and
// SRGGB12_CSI2P, V4L2's *10P/*12P), stored as bytes (a uint8 .npy of (H, stride) per frame, as
// picamera2's capture_array("raw") gives): 10-bit, four pixels in five bytes (four high bytes,
// then one byte of the four pixels' two low bits, the first in bits 1-0); 12-bit, two pixels in
// three bytes (two high bytes, then the low nibbles, the first in bits 3-0). `width`: the
// pixels per row (0: every whole group the stride holds; the stride may be padded). Values come
// out as the sensor's (0 .. 2^bits - 1, the full scale). BadInput naming `what` unless the input
// is one channel of bytes (0-255 integers, from an 8-bit file) wide enough for `width`.
enum class RawPacking { None, Csi2p10, Csi2p12 };
RawPacking parse_raw_packing(const std::string& s, const std::string& name = "--raw-packing");  // none | csi2p10 | csi2p12
Video unpack_raw(const Video& bytes, RawPacking packing, int width, const std::string& what);

// A raw Bayer mosaic (one channel, the colour filter's 2x2 pattern from the top-left pixel) to
// RGB at half the size, as LenslessPiCam does: each 2x2 block's red, the mean of its two greens,
// its blue (no interpolation: every output value is the block's own samples). An odd last row
// or column is dropped. BadInput naming `what` unless the mosaic has one channel and at least 2x2.
enum class Bayer { None, RGGB, BGGR, GRBG, GBRG };
Bayer parse_bayer(const std::string& s, const std::string& name = "--bayer");  // none | rggb | bggr | grbg | gbrg
Video demosaic(const Video& raw, Bayer pattern, const std::string& what);
// A 0/1 mask of the mosaic (1: kept) to the RGB blocks: a value is kept only where every sample
// it is made of is.
Video demosaic_mask(const Video& mask, Bayer pattern, const std::string& what);

// BadInput unless factor is an integer from 1 to 64; `what` names the data or option.
void check_downsample_factor(int factor, const std::string& what);

// Box-averages factor x factor blocks (1 = unchanged) in double precision; trailing
// rows/columns that do not fill a block are dropped.
Video downsample(const Video& v, int factor, const std::string& what);

enum class Norm { None, Max, L2, Sum };
Norm parse_norm(const std::string& s);  // "none" | "max" | "l2" | "sum"
// Scales the whole video by one factor (so frames stay comparable) and returns it. An
// all-zero video cannot be normalised: BadInput naming `what`.
float normalise(Video& v, Norm n, const std::string& what);

}  // namespace stinr
