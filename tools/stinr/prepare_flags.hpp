#pragma once
// The preprocessing flags of the commands that read a PSF and measurements (reconstruct, plan):
// background (--bg, --bg-region, --background), downsampling (--downsample, --psf-downsample),
// orientation (--flip) and channel order (--bgr), as io/dataset.hpp's PrepareOptions.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "io/dataset.hpp"
#include "io/prepare_settings.hpp"

namespace stinr::cli {

using PrepareFlags = PrepareSettings;  // the library's description (io/prepare_settings.hpp)

void add_prepare_flags(CLI::App* cmd, PrepareFlags& f);
// Checked (BadInput naming the flag), before any file is read.
PrepareOptions prepare_options(const PrepareFlags& f);
// The warnings a user should see about the data as loaded: saturated values in the PSF and in
// the measurements (with what the method does with them), a PSF resized to the data, and the
// frames found in `meas` when it is one file (a TIFF stack or a video).
void warn_about(const DataPair& d, const std::string& method, const std::string& meas);

}  // namespace stinr::cli
