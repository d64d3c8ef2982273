#pragma once
// How the scene benchmark scores a reconstruction against its truth: quality overall and per
// region, and a motion estimate against the true motion (endpoint errors on the moving and the
// still parts of the object, and how smooth its tracks are). No I/O.
#include "core/metrics.hpp"
#include "core/video.hpp"

namespace stinr::quality {

// PSNR / SSIM after the least-squares scale fit (core/metrics.hpp: evaluate), and PSNR on the
// still and the moving pixels (its regions: present and unchanged, changed by at least 0.05).
struct Quality {
  double psnr = 0, ssim = 0, psnr_still = 0, psnr_moving = 0;
  long still_px = 0, moving_px = 0;
};
Quality quality_of(const Video& truth, const Video& rec);

// A reference field (frames x 2 x H x W, to frame 0) against the true one on the object (the
// pixels of frames 1.. brighter than kObjectBright of the truth's maximum, inr/motion_field.hpp):
//   epe_moving  mean |estimate - truth| where the truth moves at least kMovingPx, beside
//   zero_moving the same for no motion at all (the score to beat);
//   epe_still   mean |estimate| where the truth moves less than kMovingPx (ideal 0);
//   accel       tracks of points well inside the object in frame 0 (every 3rd pixel whose 3 x 3
//               neighbourhood is on the object), followed through every frame by each field:
//               the mean |p(f+1) - 2 p(f) + p(f-1)| in pixels, for the estimate and the truth.
constexpr double kMovingPx = 0.5;
struct MotionQuality {
  double epe_moving = 0, zero_moving = 0, epe_still = 0, epe_object = 0, zero_object = 0;
  long moving_px = 0, still_px = 0;
  double accel = 0, accel_true = 0;
  long tracks = 0;
};
MotionQuality motion_quality(const Video& estimate, const Video& truth_field, const Video& truth);

}  // namespace stinr::quality
