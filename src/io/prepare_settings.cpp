#include "io/prepare_settings.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/preprocess.hpp"

namespace stinr {

const std::vector<PrepareSettingSpec>& prepare_setting_specs() {
  static const std::vector<PrepareSettingSpec> t = {
      {"background", "--bg", "Background of the PSF and measurements: none | corner (rows and columns 5-14) | VALUE"},
      {"bg_region", "--bg-region",
       "Background of the PSF and measurements: the mean of rows R0..R1-1 and columns C0..C1-1 of each frame and channel "
       "(R0 R1 C0 C1; instead of the background)"},
      {"dark", "--background", "A dark frame (one image of the measurements' size) subtracted from every measurement frame first"},
      {"downsample", "--downsample", "Box-downsample PSF and measurements by this factor (an integer, 1-64; default 1)"},
      {"psf_downsample", "--psf-downsample",
       "The PSF's own factor (default the downsampling's); a PSF that is then an integer multiple of the measurements' size "
       "is box-downsampled to it"},
      {"flip", "--flip", "Flip the PSF and measurements: none | ud | lr | both"},
      {"bgr", "--bgr", "The files store blue, green, red: reverse the channels to RGB"},
      {"bayer", "--bayer",
       "The PSF and measurements are raw Bayer mosaics (one channel) of this pattern from the top-left pixel: none | rggb | "
       "bggr | grbg | gbrg; demosaiced to RGB at half the size (each 2x2 block's red, mean green and blue)"},
      {"bit_depth", "--bit-depth",
       "The sensor's bits (8-16) where the files store more (a 12-bit sensor in a 16-bit PNG): values at 2^N - 1 are "
       "saturated, above it refused"},
      {"raw_packing", "--raw-packing",
       "Every file holds packed raw bytes as the Raspberry Pi camera's CSI-2 receiver writes them (picamera2's "
       "capture_array(\"raw\") saved as a uint8 .npy, one row of bytes per sensor row): none | csi2p10 | csi2p12; "
       "unpacked to the sensor's 10- or 12-bit values first (its full scale for saturation)"},
      {"raw_width", "--raw-width",
       "With the raw packing: the sensor's pixels per row where the rows of bytes are padded (the stride), e.g. 4056 for "
       "the HQ camera's full frame in a 6112-byte stride (default: every whole pixel group a row holds)"},
  };
  return t;
}

std::string setting_name(const std::string& keyword, SettingNames names) {
  if (names == SettingNames::Keywords) return keyword;
  for (const PrepareSettingSpec& s : prepare_setting_specs())
    if (keyword == s.keyword) return s.flag;
  return keyword;
}

PrepareOptions prepare_options(const PrepareSettings& s, SettingNames names,
                               const std::function<std::string(const std::string&)>& where) {
  auto name = [&](const char* keyword) {
    const std::string n = setting_name(keyword, names);
    return n + (where ? where(n) : std::string());
  };
  PrepareOptions p;
  if (!s.bg_region.empty()) {
    if (s.bg_region.size() != 4) bad_input(name("bg_region") + ": expected 4 values, R0 R1 C0 C1");
    if (s.bg != "none")
      bad_input(name("bg_region") + ": give " + setting_name("background", names) + " or " + setting_name("bg_region", names) +
                ", not both");
    p.bg = region_background(s.bg_region[0], s.bg_region[1], s.bg_region[2], s.bg_region[3], name("bg_region"));
  } else {
    p.bg = parse_background(s.bg, name("background"));
  }
  for (auto [key, v] : {std::pair{"downsample", s.downsample}, {"psf_downsample", s.psf_downsample}})
    if (v) check_downsample_factor(*v, setting_name(key, names) + " " + std::to_string(*v) + (where ? where(setting_name(key, names)) : ""));
  p.downsample = s.downsample.value_or(1);
  p.psf_downsample = s.psf_downsample.value_or(0);
  p.flip = parse_flip(s.flip, name("flip"));
  p.bgr = s.bgr;
  p.dark = s.dark;
  p.bayer = parse_bayer(s.bayer, name("bayer"));
  if (s.bit_depth && (*s.bit_depth < 8 || *s.bit_depth > 16))
    bad_input(name("bit_depth") + " " + std::to_string(*s.bit_depth) + ": expected 8 to 16 bits");
  p.bit_depth = s.bit_depth.value_or(0);
  p.packing = parse_raw_packing(s.raw_packing, name("raw_packing"));
  if (s.raw_width && (*s.raw_width < 1 || *s.raw_width > 65536))
    bad_input(name("raw_width") + " " + std::to_string(*s.raw_width) + ": expected 1 to 65536 pixels");
  if (s.raw_width && p.packing == RawPacking::None)
    bad_input(name("raw_width") + ": applies to packed raw (give " + setting_name("raw_packing", names) + " csi2p10 or csi2p12)");
  p.raw_width = s.raw_width.value_or(0);
  return p;
}

}  // namespace stinr
