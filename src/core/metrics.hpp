#pragma once
// Image quality against a ground truth, on the [0, 1] scale (data range 1).
//  PSNR: 10 log10(1 / MSE) over all channels and pixels of a frame.
//  SSIM: Wang, Bovik, Sheikh, Simoncelli 2004: Gaussian window sigma 1.5 truncated at 3.5 sigma
//        (11 taps), K1 = 0.01, K2 = 0.03, borders by reflection, mean over the image less the
//        5-pixel border, averaged over channels. This is scikit-image's structural_similarity
//        with gaussian_weights=True, use_sample_covariance=False, data_range=1.
#include <vector>

#include "core/video.hpp"

namespace stinr {

double psnr(const float* truth, const float* rec, size_t n);
double ssim(const float* truth, const float* rec, int height, int width);

struct FrameMetrics {
  double psnr = 0, ssim = 0;
};
// PSNR over a set of pixels, all frames together. Pixels are split by the truth's range over
// time: "static" where the object is present (max over frames > 0.05) and does not change
// (max - min < 0.01), "moving" where it changes by at least 0.05. Background and faint changes
// are in neither.
struct RegionMetrics {
  double psnr = 0;
  long pixels = 0;  // per frame and channel
};

struct VideoMetrics {
  std::vector<FrameMetrics> frames;
  double psnr_mean = 0, ssim_mean = 0;
  double scale = 1;  // the factor applied to the reconstruction
  RegionMetrics static_region, moving_region;
};

// Frame by frame. fit_scale: first multiply the reconstruction by the one factor s that
// minimises ||s rec - truth||^2 over the whole video (reconstructions have an arbitrary global
// scale); then values are clipped to [0, 1] as an 8/16-bit picture of them would be.
// Shapes must agree (BadInput otherwise).
VideoMetrics evaluate(const Video& truth, const Video& rec, bool fit_scale);
// BadInput naming `what` when the truth is empty or constant: PSNR against it is undefined (its
// range is zero) and SSIM degenerates, so `stinr eval` and Python's evaluate() refuse it.
void check_truth_varies(const Video& truth, const std::string& what);

}  // namespace stinr
