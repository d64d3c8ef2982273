#pragma once
// The preprocessing flags of the commands that read a PSF and measurements (reconstruct, plan):
// background (--bg, --bg-region, --background), downsampling (--downsample, --psf-downsample),
// orientation (--flip) and channel order (--bgr), as io/dataset.hpp's PrepareOptions.
#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "io/dataset.hpp"

namespace stinr::cli {

struct PrepareFlags {
  std::string bg = "none";
  std::vector<int> bg_region;  // R0 R1 C0 C1
  std::string background;      // a dark frame
  std::optional<int> downsample, psf_downsample;
  std::string flip = "none";
  bool bgr = false;
};

void add_prepare_flags(CLI::App* cmd, PrepareFlags& f);
// Checked (BadInput naming the flag), before any file is read.
PrepareOptions prepare_options(const PrepareFlags& f);
// The warnings a user should see about the data as loaded: saturated values in the PSF and in
// the measurements (with what the method does with them), a PSF resized to the data.
void warn_about(const DataPair& d, const std::string& method);

}  // namespace stinr::cli
