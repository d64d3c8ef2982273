#include "sim/builtin.hpp"

#include <kiss_fftnd.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr {

Video synthetic_psf(int height, int width, int channels, uint64_t seed) {
  if (height < 1 || width < 1) bad_input("synthetic PSF: size must be positive");
  // Work on a grid twice the size so the far field is sampled finely, then take the centre.
  const int H = 2 * height, W = 2 * width;
  Rng rng(seed);
  const int bumps = 24;
  std::vector<double> bx(bumps), by(bumps), ba(bumps), br(bumps);
  for (int i = 0; i < bumps; ++i) {
    bx[size_t(i)] = rng.uniform(0.25f, 0.75f) * W;
    by[size_t(i)] = rng.uniform(0.25f, 0.75f) * H;
    ba[size_t(i)] = rng.uniform(-1.f, 1.f) * 40.0;
    br[size_t(i)] = rng.uniform(0.06f, 0.12f) * std::min(H, W) * 0.5;
  }
  std::vector<kiss_fft_cpx> field(size_t(H) * W), out(field.size());
  const double R = 0.25 * std::min(H, W);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double dy = y - H / 2.0, dx = x - W / 2.0;
      if (dx * dx + dy * dy > R * R) continue;
      double phi = 0;
      for (int i = 0; i < bumps; ++i) {
        const double ex = x - bx[size_t(i)], ey = y - by[size_t(i)];
        phi += ba[size_t(i)] * std::exp(-(ex * ex + ey * ey) / (2 * br[size_t(i)] * br[size_t(i)]));
      }
      field[size_t(y) * W + x] = {float(std::cos(phi)), float(std::sin(phi))};
    }
  const int dims[2] = {H, W};
  kiss_fftnd_cfg cfg = kiss_fftnd_alloc(dims, 2, 0, nullptr, nullptr);
  kiss_fftnd(cfg, field.data(), out.data());
  kiss_fft_free(cfg);
  Video psf(Shape{1, channels, height, width});
  double sum = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      // fftshift: frequency 0 at the centre pixel (height/2, width/2).
      const int fy = ((y - height / 2) % H + H) % H, fx = ((x - width / 2) % W + W) % W;
      const kiss_fft_cpx c = out[size_t(fy) * W + fx];
      const double v = double(c.r) * c.r + double(c.i) * c.i;
      psf.at(0, 0, y, x) = float(v);
      sum += v;
    }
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
