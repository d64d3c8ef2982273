#include "pipeline/history.hpp"

#include <algorithm>

#include <cmath>

namespace stinr::pipeline {

namespace {

// The sum of term(f, c, i, j) over every pixel of every plane, in storage order.
template <class Term>
double sum_pixels(const Shape& s, Term term) {
  double sum = 0;
  for (int f = 0; f < s.frames; ++f)
    for (int c = 0; c < s.channels; ++c)
      for (int i = 0; i < s.height; ++i)
        for (int j = 0; j < s.width; ++j) sum += term(f, c, i, j);
  return sum;
}

}  // namespace

double tv_isotropic(const Video& x) {
  const Shape& s = x.shape;
  return sum_pixels(s, [&](int f, int c, int i, int j) {
    const double v = x.at(f, c, i, j);
    const double di = i + 1 < s.height ? x.at(f, c, i + 1, j) - v : 0.0;
    const double dj = j + 1 < s.width ? x.at(f, c, i, j + 1) - v : 0.0;
    return std::sqrt(di * di + dj * dj);
  });
}

double tv_space_time(const Video& x, double mu_t, bool joint) {
  const Shape& s = x.shape;
  return sum_pixels(s, [&](int f, int c, int i, int j) {
    const double v = x.at(f, c, i, j);
    const double di = i + 1 < s.height ? x.at(f, c, i + 1, j) - v : 0.0;
    const double dj = j + 1 < s.width ? x.at(f, c, i, j + 1) - v : 0.0;
    const double dt = f + 1 < s.frames ? mu_t * (x.at(f + 1, c, i, j) - v) : 0.0;
    return joint ? std::sqrt(di * di + dj * dj + dt * dt) : std::sqrt(di * di + dj * dj) + std::fabs(dt);
  });
}

double tv_anisotropic_circular(const Video& x) {
  const Shape& s = x.shape;
  return sum_pixels(s, [&](int f, int c, int i, int j) {
    const double v = x.at(f, c, i, j);
    return std::fabs(x.at(f, c, (i + 1) % s.height, j) - v) + std::fabs(x.at(f, c, i, (j + 1) % s.width) - v);
  });
}

VideoMetrics quality(const Video& truth, Video x) {
  for (float& v : x.data) v = std::max(v, 0.f);
  return evaluate(truth, x, true);
}

void score(LossPoint& p, const Video& truth, const Video& x) {
  const VideoMetrics m = quality(truth, x);
  p.psnr = m.psnr_mean, p.ssim = m.ssim_mean;
}

}  // namespace stinr::pipeline
