#include "core/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"

namespace stinr {
namespace {

// Separable Gaussian filter, sigma 1.5, radius int(3.5 sigma + 0.5) = 5, mirror borders
// (scipy's 'reflect': d c b a | a b c d | d c b a), in double.
std::vector<double> gauss_filter(const std::vector<double>& img, int h, int w) {
  constexpr int R = 5;
  double k[2 * R + 1], sum = 0;
  for (int i = -R; i <= R; ++i) sum += k[i + R] = std::exp(-0.5 * i * i / (1.5 * 1.5));
  for (double& v : k) v /= sum;
  auto mirror = [](int i, int n) {
    while (i < 0 || i >= n) i = i < 0 ? -i - 1 : 2 * n - i - 1;
    return i;
  };
  std::vector<double> tmp(img.size()), out(img.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double acc = 0;
      for (int i = -R; i <= R; ++i) acc += k[i + R] * img[size_t(y) * w + size_t(mirror(x + i, w))];
      tmp[size_t(y) * w + x] = acc;
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double acc = 0;
      for (int i = -R; i <= R; ++i) acc += k[i + R] * tmp[size_t(mirror(y + i, h)) * w + x];
      out[size_t(y) * w + x] = acc;
    }
  return out;
}

}  // namespace

double psnr(const float* truth, const float* rec, size_t n) {
  double se = 0;
  for (size_t i = 0; i < n; ++i) {
    const double d = double(rec[i]) - truth[i];
    se += d * d;
  }
  const double mse = se / double(n);
  return mse > 0 ? 10 * std::log10(1.0 / mse) : 100.0;  // identical: capped, never Inf
}

double ssim(const float* truth, const float* rec, int h, int w) {
  constexpr double C1 = 0.01 * 0.01, C2 = 0.03 * 0.03;
  const size_t n = size_t(h) * w;
  std::vector<double> x(truth, truth + n), y(rec, rec + n), xx(n), yy(n), xy(n);
  for (size_t i = 0; i < n; ++i) {
    xx[i] = x[i] * x[i];
    yy[i] = y[i] * y[i];
    xy[i] = x[i] * y[i];
  }
  const auto mx = gauss_filter(x, h, w), my = gauss_filter(y, h, w);
  const auto sxx = gauss_filter(xx, h, w), syy = gauss_filter(yy, h, w), sxy = gauss_filter(xy, h, w);
  constexpr int pad = 5;  // (11 - 1) / 2: the border the mean leaves out
  double sum = 0;
  size_t count = 0;
  for (int r = pad; r < h - pad; ++r)
    for (int c = pad; c < w - pad; ++c) {
      const size_t i = size_t(r) * w + c;
      const double vx = sxx[i] - mx[i] * mx[i], vy = syy[i] - my[i] * my[i], cxy = sxy[i] - mx[i] * my[i];
      sum += ((2 * mx[i] * my[i] + C1) * (2 * cxy + C2)) / ((mx[i] * mx[i] + my[i] * my[i] + C1) * (vx + vy + C2));
      ++count;
    }
  if (count == 0) bad_input("SSIM needs frames of at least 11x11 pixels, got " + std::to_string(h) + "x" + std::to_string(w));
  return sum / double(count);
}

VideoMetrics evaluate(const Video& truth, const Video& rec, bool fit_scale) {
  if (!(truth.shape == rec.shape))
    bad_input("evaluate: ground truth is " + truth.shape.str() + " (frames x channels x H x W) but the reconstruction is " +
              rec.shape.str());
  VideoMetrics m;
  if (fit_scale) {
    double num = 0, den = 0;
    for (size_t i = 0; i < rec.data.size(); ++i) {
      num += double(rec.data[i]) * truth.data[i];
      den += double(rec.data[i]) * rec.data[i];
    }
    m.scale = den > 0 ? num / den : 1.0;
  }
  const Shape& s = truth.shape;
  // Regions from the truth's range over time; squared errors on the scaled, clipped estimate.
  {
    const size_t px = s.plane() * size_t(s.channels);
    double se_static = 0, se_moving = 0;
    long n_static = 0, n_moving = 0;
    for (size_t i = 0; i < px; ++i) {
      float lo = 1e30f, hi = -1e30f;
      for (int f = 0; f < s.frames; ++f) lo = std::min(lo, truth.plane(f, 0)[i]), hi = std::max(hi, truth.plane(f, 0)[i]);
      const bool is_static = hi > 0.05f && hi - lo < 0.01f, is_moving = hi - lo >= 0.05f;
      if (!is_static && !is_moving) continue;
      double se = 0;
      for (int f = 0; f < s.frames; ++f) {
        const double d = std::clamp(double(rec.plane(f, 0)[i]) * m.scale, 0.0, 1.0) - truth.plane(f, 0)[i];
        se += d * d;
      }
      (is_static ? se_static : se_moving) += se;
      ++(is_static ? n_static : n_moving);
    }
    auto region = [&](double se, long n) {
      RegionMetrics r;
      r.pixels = n;
      r.psnr = n > 0 ? (se > 0 ? 10 * std::log10(double(n) * s.frames / se) : 100.0) : 0.0;
      return r;
    };
    m.static_region = region(se_static, n_static);
    m.moving_region = region(se_moving, n_moving);
  }
  std::vector<float> r(s.plane() * size_t(s.channels));
  for (int f = 0; f < s.frames; ++f) {
    const float* t = truth.plane(f, 0);
    const float* q = rec.plane(f, 0);
    for (size_t i = 0; i < r.size(); ++i) r[i] = float(std::clamp(double(q[i]) * m.scale, 0.0, 1.0));
    FrameMetrics fm;
    fm.psnr = psnr(t, r.data(), r.size());
    for (int c = 0; c < s.channels; ++c) fm.ssim += ssim(t + size_t(c) * s.plane(), r.data() + size_t(c) * s.plane(), s.height, s.width);
    fm.ssim /= s.channels;
    m.frames.push_back(fm);
    m.psnr_mean += fm.psnr / s.frames;
    m.ssim_mean += fm.ssim / s.frames;
  }
  return m;
}

void check_truth_varies(const Video& truth, const std::string& what) {
  const auto [lo, hi] = std::minmax_element(truth.data.begin(), truth.data.end());
  if (truth.data.empty() || !(*hi > *lo))
    bad_input(what + ": the truth is constant (" + num(truth.data.empty() ? 0.0 : double(*hi)) +
              "), so PSNR and SSIM against it mean nothing");
}

}  // namespace stinr
