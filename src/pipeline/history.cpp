#include "pipeline/history.hpp"

#include <algorithm>

#include "core/metrics.hpp"

namespace stinr::pipeline {

double tv_isotropic(const Video& x) {
  const Shape& s = x.shape;
  double tv = 0;
  for (int f = 0; f < s.frames; ++f)
    for (int c = 0; c < s.channels; ++c)
      for (int i = 0; i < s.height; ++i)
        for (int j = 0; j < s.width; ++j) {
          const double v = x.at(f, c, i, j);
          const double di = i + 1 < s.height ? x.at(f, c, i + 1, j) - v : 0.0;
          const double dj = j + 1 < s.width ? x.at(f, c, i, j + 1) - v : 0.0;
          tv += std::sqrt(di * di + dj * dj);
        }
  return tv;
}

double tv_anisotropic_circular(const Video& x) {
  const Shape& s = x.shape;
  double tv = 0;
  for (int f = 0; f < s.frames; ++f)
    for (int c = 0; c < s.channels; ++c)
      for (int i = 0; i < s.height; ++i)
        for (int j = 0; j < s.width; ++j) {
          const double v = x.at(f, c, i, j);
          tv += std::fabs(x.at(f, c, (i + 1) % s.height, j) - v) + std::fabs(x.at(f, c, i, (j + 1) % s.width) - v);
        }
  return tv;
}

void score(LossPoint& p, const Video& truth, const Video& x) {
  Video clipped = x;
  for (float& v : clipped.data) v = std::max(v, 0.f);
  const VideoMetrics m = evaluate(truth, clipped, true);
  p.psnr = m.psnr_mean, p.ssim = m.ssim_mean;
}

}  // namespace stinr::pipeline
