#include "bench_common.hpp"

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/preprocess.hpp"
#include "io/image_io.hpp"

namespace stinr::cli {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string t; std::getline(in, t, ',');)
    if (!t.empty()) out.push_back(t);
  return out;
}

std::vector<double> parse_photons(const std::string& flag, const std::string& list) {
  std::vector<double> out;
  for (const std::string& p : split_list(list)) {
    char* end = nullptr;
    const double v = std::strtod(p.c_str(), &end);
    if (end == p.c_str() || *end || !(v > 0) || v > 1e9) bad_input(flag + " " + p + ": a photon level must be a number in (0, 1e9]");
    out.push_back(v);
  }
  return out;
}

std::string real_psf_path(const std::string& given) {
  if (!given.empty()) return given;
  const std::string shared = "../shared/data/diffusercam/psf_sample.tif";
  std::error_code ec;
  return std::filesystem::exists(shared, ec) ? shared : "";
}

Video load_real_psf(const std::vector<quality::BenchCase>& cases, const std::string& path) {
  bool need = false;
  for (const quality::BenchCase& c : cases) need = need || quality::real_psf_factor(c.psf) > 0;
  if (!need) return Video();
  if (path.empty())
    bad_input("cases through the real PSF need ../shared/data/diffusercam/psf_sample.tif or --real-psf FILE (or --psfs microlens)");
  Video real = to_unit(read_image(path));
  subtract_background(real, parse_background("corner"), path);
  return real;
}

}  // namespace stinr::cli
