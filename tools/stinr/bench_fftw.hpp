#pragma once
// The benchmark's reference column: the same forward model (pad, r2c, multiply, c2r, crop)
// on FFTW single precision, single thread, FFTW_MEASURE plans, same padded sizes.
// libfftw3f.so.3 is opened at run time when installed; stinr never links FFTW (GPL).
#include <memory>
#include <string>

#include "core/video.hpp"
#include "ops/op_params.hpp"

namespace stinr::cli {

class FftwConv {
 public:
  // Null (with `why`) when FFTW is not installed.
  static std::unique_ptr<FftwConv> open(std::string* why);
  virtual ~FftwConv() = default;
  // Median milliseconds of one apply + adjoint over `repeats` runs.
  virtual double median_ms(const Video& psf, const FftShape& s, int repeats) = 0;
};

}  // namespace stinr::cli
