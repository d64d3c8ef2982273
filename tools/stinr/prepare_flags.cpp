#include "prepare_flags.hpp"

#include <cstdio>

#include "core/error.hpp"
#include "options.hpp"

namespace stinr::cli {

void add_prepare_flags(CLI::App* cmd, PrepareFlags& f) {
  cmd->add_option("--bg", f.bg, "Background of the PSF and measurements: none | corner (rows and columns 5-14) | VALUE")
      ->capture_default_str();
  cmd->add_option("--bg-region", f.bg_region,
                  "Background of the PSF and measurements: the mean of rows R0..R1-1 and columns C0..C1-1 of each frame "
                  "and channel (R0 R1 C0 C1; instead of --bg)")
      ->expected(4);
  cmd->add_option("--background", f.background, "A dark frame (one image of the measurements' size) subtracted from every measurement frame first");
  add_optional(cmd, "--downsample", f.downsample, "Box-downsample PSF and measurements by this factor (an integer, 1-64; default 1)");
  add_optional(cmd, "--psf-downsample", f.psf_downsample,
               "The PSF's own factor (default --downsample's); a PSF that is then an integer multiple of the "
               "measurements' size is box-downsampled to it");
  cmd->add_option("--flip", f.flip, "Flip the PSF and measurements: none | ud | lr | both")->capture_default_str();
  cmd->add_flag("--bgr", f.bgr, "The files store blue, green, red: reverse the channels to RGB");
}

PrepareOptions prepare_options(const PrepareFlags& f) {
  PrepareOptions p;
  if (!f.bg_region.empty()) {
    if (f.bg != "none") bad_input("--bg-region" + origin("--bg-region") + ": give --bg or --bg-region, not both");
    p.bg = region_background(f.bg_region[0], f.bg_region[1], f.bg_region[2], f.bg_region[3]);
  } else {
    p.bg = parse_background(f.bg);
  }
  for (auto [flag, v] : {std::pair{"--downsample", f.downsample}, {"--psf-downsample", f.psf_downsample}})
    if (v) check_downsample_factor(*v, std::string(flag) + " " + std::to_string(*v) + origin(flag));
  p.downsample = f.downsample.value_or(1);
  p.psf_downsample = f.psf_downsample.value_or(0);
  p.flip = parse_flip(f.flip);
  p.bgr = f.bgr;
  p.dark = f.background;
  return p;
}

void warn_about(const DataPair& d, const std::string& method) {
  // One value at full scale is a picture scaled to its maximum (as simulate writes a PSF); more is clipping.
  if (d.psf_saturated > 1)
    std::fprintf(stderr, "warning: %ld PSF value(s) are saturated (at the file's full scale or a plateau at the maximum): the PSF's brightest "
                 "caustics are clipped, which blurs the reconstruction; capture it with a shorter exposure\n", d.psf_saturated);
  if (d.saturated > 0)
    std::fprintf(stderr, "warning: %ld measurement value(s) (%.2f%%) are saturated (stored at the file's full scale): %s\n",
                 d.saturated, 100.0 * double(d.saturated) / double(d.meas.data.size()),
                 method == "admm" || method == "wiener" ? "--method admm and wiener use them as measured; fista, udn and inr leave them out"
                                                        : "they are left out of the loss");
  if (d.psf_frames > 1)
    std::fprintf(stderr, "note: the PSF file holds %d images: their mean is the PSF\n", d.psf_frames);
  if (d.psf_resized > 1)
    std::fprintf(stderr, "note: the PSF is %dx the measurements' size: box-downsampled by %d to match\n", d.psf_resized,
                 d.psf_resized);
}

}  // namespace stinr::cli
