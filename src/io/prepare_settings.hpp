#pragma once
// The preprocessing of a PSF and its measurements described once: each setting's command-line
// flag, Python keyword and text, from which `reconstruct`'s and `plan`'s flags
// (tools/stinr/prepare_flags) and `stinr.load`'s keywords come, and one check of the values
// into io/dataset.hpp's PrepareOptions, its errors naming the setting as the caller spells it.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/dataset.hpp"

namespace stinr {

struct PrepareSettings {
  std::string bg = "none";     // none | corner | a value
  std::vector<int> bg_region;  // R0 R1 C0 C1 (instead of bg)
  std::string dark;            // a dark frame's file
  std::optional<int> downsample, psf_downsample;
  std::string flip = "none";
  bool bgr = false;
  std::string bayer = "none";  // none | rggb | bggr | grbg | gbrg
  std::optional<int> bit_depth;
  std::string raw_packing = "none";  // none | csi2p10 | csi2p12
  std::optional<int> raw_width;
};

struct PrepareSettingSpec {
  const char* keyword;  // Python's
  const char* flag;     // the command line's
  const char* doc;
};
const std::vector<PrepareSettingSpec>& prepare_setting_specs();

// A setting's name for messages, as the caller spells it: by its keyword (the Python
// keyword), or its flag when `flags` is true.
enum class SettingNames { Keywords, Flags };
std::string setting_name(const std::string& keyword, SettingNames names);

// Checked (BadInput naming the setting, followed by `where(name)`, e.g. the config file it came
// from), before any file is read.
PrepareOptions prepare_options(const PrepareSettings& s, SettingNames names,
                               const std::function<std::string(const std::string&)>& where = {});

}  // namespace stinr
