#include "sim/builtin.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr {

namespace {

// In-place box blur of radius r along rows (stride 1) or columns (stride w) of an h x w grid.
void box_blur(std::vector<double>& g, int h, int w, int r, bool along_rows) {
  const int n = along_rows ? w : h, lines = along_rows ? h : w;
  const size_t step = along_rows ? 1 : size_t(w);
  std::vector<double> line(static_cast<size_t>(n)), out(static_cast<size_t>(n));
  for (int l = 0; l < lines; ++l) {
    const size_t base = along_rows ? size_t(l) * w : size_t(l);
    for (int i = 0; i < n; ++i) line[size_t(i)] = g[base + size_t(i) * step];
    double acc = 0;
    for (int i = -r; i <= r; ++i) acc += line[size_t(std::clamp(i, 0, n - 1))];
    for (int i = 0; i < n; ++i) {
      out[size_t(i)] = acc / (2 * r + 1);
      acc += line[size_t(std::min(i + r + 1, n - 1))] - line[size_t(std::max(i - r, 0))];
    }
    for (int i = 0; i < n; ++i) g[base + size_t(i) * step] = out[size_t(i)];
  }
}

}  // namespace

Video synthetic_psf(int height, int width, int channels, uint64_t seed) {
  if (height < 1 || width < 1) bad_input("synthetic PSF: size must be positive");
  if (channels != 1 && channels != 3) bad_input("synthetic PSF: channels must be 1 or 3");
  // Diffuser surface: white noise smoothed by three box passes (close to a Gaussian), on a grid
  // 4x finer than the sensor so each sensor pixel receives ~16 rays.
  constexpr int kOver = 4;
  const int H = kOver * height, W = kOver * width;
  Rng rng(seed);
  std::vector<double> surf(size_t(H) * W);
  for (auto& v : surf) v = rng.uniform(-1.f, 1.f);
  const int radius = std::max(1, int(0.025 * std::min(H, W)));
  for (int pass = 0; pass < 3; ++pass) {
    box_blur(surf, H, W, radius, true);
    box_blur(surf, H, W, radius, false);
  }
  // Thin-element ray optics: a ray through the surface at r lands at r + k grad(h). Folds of
  // this map (where its Jacobian I + k Hess(h) is singular) are the bright caustic lines. k is
  // set so the 99th percentile of |k Hess(h)| is 3, far past the first fold.
  auto at = [&](int y, int x) { return surf[size_t(std::clamp(y, 0, H - 1)) * W + size_t(std::clamp(x, 0, W - 1))]; };
  std::vector<double> curv;
  for (int y = 1; y < H - 1; y += 3)
    for (int x = 1; x < W - 1; x += 3)
      curv.push_back(std::fabs(at(y, x + 1) - 2 * at(y, x) + at(y, x - 1)) + std::fabs(at(y + 1, x) - 2 * at(y, x) + at(y - 1, x)));
  double k = 1;
  if (!curv.empty()) {
    std::nth_element(curv.begin(), curv.begin() + long(curv.size() * 99 / 100), curv.end());
    const double c99 = curv[curv.size() * 99 / 100];
    if (c99 > 0) k = 3.0 / c99;
  }
  Video psf(Shape{1, channels, height, width});
  // A square aperture over the central 70% of the diffuser, as in a DiffuserCam housing.
  const int y0 = int(0.15 * H), y1 = int(0.85 * H), x0 = int(0.15 * W), x1 = int(0.85 * W);
  double sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const double gy = 0.5 * (at(y + 1, x) - at(y - 1, x)), gx = 0.5 * (at(y, x + 1) - at(y, x - 1));
      const double py = (y + k * gy) / kOver, px = (x + k * gx) / kOver;  // landing point, sensor pixels
      const int iy = int(std::floor(py)), ix = int(std::floor(px));
      const double fy = py - iy, fx = px - ix;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int yy = iy + dy, xx = ix + dx;
          if (yy < 0 || xx < 0 || yy >= height || xx >= width) continue;
          const double wgt = (dy ? fy : 1 - fy) * (dx ? fx : 1 - fx);
          psf.at(0, 0, yy, xx) += float(wgt);
          sum += wgt;
        }
    }
  if (!(sum > 0)) bad_input("synthetic PSF: no ray reached the sensor");
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float v = float(psf.at(0, 0, y, x) / sum);
      for (int c = 0; c < channels; ++c) psf.at(0, c, y, x) = v;
    }
  return psf;
}

Video test_chart(int height, int width, int channels) {
  Video v(Shape{1, channels, height, width});
  const double s = std::min(height, width);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double u = (x - width / 2.0) / s, w = (y - height / 2.0) / s;
      double val = 0;
      auto disc = [&](double cx, double cy, double r) { return (u - cx) * (u - cx) + (w - cy) * (w - cy) < r * r; };
      if (disc(-0.22, -0.18, 0.12)) val = 1.0;
      if (disc(0.2, -0.2, 0.07)) val = 0.6;
      const double rr = std::sqrt((u - 0.18) * (u - 0.18) + (w - 0.18) * (w - 0.18));
      if (rr > 0.08 && rr < 0.13) val = 0.8;
      if (w > 0.1 && w < 0.32 && u > -0.35 && u < -0.05 && int(std::floor((u + 0.35) * 30)) % 2 == 0) val = 0.5;
      for (int c = 0; c < channels; ++c) v.at(0, c, y, x) = float(val * (channels == 3 ? (0.6 + 0.2 * c) : 1.0));
    }
  return v;
}

}  // namespace stinr
