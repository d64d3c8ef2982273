#include "prepare_flags.hpp"

#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "options.hpp"

namespace stinr::cli {

namespace {
const char* doc(const char* keyword) {
  for (const PrepareSettingSpec& s : prepare_setting_specs())
    if (std::string(keyword) == s.keyword) return s.doc;
  return "";
}
}  // namespace

void add_prepare_flags(CLI::App* cmd, PrepareFlags& f) {
  // The texts from the library's description (io/prepare_settings.hpp), as Python's load has them.
  cmd->add_option("--bg", f.bg, doc("background"))->capture_default_str();
  cmd->add_option("--bg-region", f.bg_region, doc("bg_region"))->expected(4);
  cmd->add_option("--background", f.dark, doc("dark"));
  add_optional(cmd, "--downsample", f.downsample, doc("downsample"));
  add_optional(cmd, "--psf-downsample", f.psf_downsample, doc("psf_downsample"));
  cmd->add_option("--flip", f.flip, doc("flip"))->capture_default_str();
  cmd->add_flag("--bgr", f.bgr, doc("bgr"));
  cmd->add_option("--bayer", f.bayer, doc("bayer"))->capture_default_str();
  add_optional(cmd, "--bit-depth", f.bit_depth, doc("bit_depth"));
  cmd->add_option("--raw-packing", f.raw_packing, doc("raw_packing"))->capture_default_str();
  add_optional(cmd, "--raw-width", f.raw_width, doc("raw_width"));
}

PrepareOptions prepare_options(const PrepareFlags& f) {
  return stinr::prepare_options(f, SettingNames::Flags, [](const std::string& flag) { return origin(flag); });
}

void warn_about(const DataPair& d, const std::string& method, const std::string& meas) {
  std::error_code ec;
  if (!std::filesystem::is_directory(meas, ec))  // one file of several frames: a TIFF stack or a video
    std::fprintf(stderr, "note: %s holds %d frame(s) (%dx%d, %d channel(s) as prepared)\n", meas.c_str(), d.meas.shape.frames,
                 d.meas.shape.height, d.meas.shape.width, d.meas.shape.channels);
  // One value at full scale is a picture scaled to its maximum (as simulate writes a PSF); more is clipping.
  if (d.psf_saturated > 1)
    std::fprintf(stderr, "warning: %ld PSF value(s) are saturated (at the file's full scale or a plateau at the maximum): the PSF's brightest "
                 "caustics are clipped, which blurs the reconstruction; capture it with a shorter exposure\n", d.psf_saturated);
  if (d.saturated > 0)
    std::fprintf(stderr, "warning: %ld measurement value(s) (%.2f%%) are saturated (stored at the file's full scale): %s\n",
                 d.saturated, 100.0 * double(d.saturated) / double(d.meas.data.size()),
                 method == "admm" || method == "wiener" ? "--method admm and wiener use them as measured; fista, udn and inr leave them out"
                                                        : "they are left out of the loss");
  if (!d.bayer_from_file.empty())
    std::fprintf(stderr, "note: the files are raw Bayer mosaics (%s, from their CFA pattern): demosaiced to RGB at half size\n",
                 d.bayer_from_file.c_str());
  if (d.psf_frames > 1)
    std::fprintf(stderr, "note: the PSF file holds %d images: their mean is the PSF\n", d.psf_frames);
  if (d.psf_resized > 1)
    std::fprintf(stderr, "note: the PSF is %dx the measurements' size: box-downsampled by %d to match\n", d.psf_resized,
                 d.psf_resized);
}

}  // namespace stinr::cli
