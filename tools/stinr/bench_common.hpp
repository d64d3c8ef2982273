#pragma once
// What the scene benchmarks share (`bench scenes`, `bench tradeoff --split`): comma lists, the
// photon levels, the procedural cases' selection and the real DiffuserCam PSF they need.
#include <string>
#include <vector>

#include "core/video.hpp"
#include "quality/cases.hpp"

namespace stinr::cli {

std::vector<std::string> split_list(const std::string& s);  // "a,b,,c" -> a, b, c
// Each value a number in (0, 1e9]; BadInput naming `flag` and the value otherwise.
std::vector<double> parse_photons(const std::string& flag, const std::string& list);

// The real PSF's file: `given`, else ../shared/data/diffusercam/psf_sample.tif when present, else "".
std::string real_psf_path(const std::string& given);
// The real PSF at full resolution, background removed, when a selected case needs it (else
// empty). BadInput, before any work, when one does and no file is found.
Video load_real_psf(const std::vector<quality::BenchCase>& cases, const std::string& path);

}  // namespace stinr::cli
