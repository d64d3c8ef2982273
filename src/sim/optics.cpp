#include "sim/optics.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"
#include "core/fft_size.hpp"

namespace stinr {

Video microlens_psf(int height, int width, int channels, uint64_t seed, const MicrolensMask& m) {
  if (height < 1 || width < 1) bad_input("microlens PSF: size must be positive");
  if (channels != 1 && channels != 3) bad_input("microlens PSF: channels must be 1 or 3");
  const int Ny = fft_size(2 * height), Nx = fft_size(2 * width);
  const int oy = (Ny - height) / 2, ox = (Nx - width) / 2;  // the mask sits in the centre
  const double pitch = m.pitch_um * 1e-6, z = m.distance_mm * 1e-3;

  // Lenslets: random centres over the mask, random focal lengths; Voronoi cells.
  Rng rng(seed);
  const int K = std::max(4, int(std::lround(double(height) * width / (m.lenslet_px * m.lenslet_px))));
  std::vector<double> cy(static_cast<size_t>(K)), cx(static_cast<size_t>(K)), f(static_cast<size_t>(K));
  for (int k = 0; k < K; ++k) {
    cy[size_t(k)] = rng.uniform() * height;
    cx[size_t(k)] = rng.uniform() * width;
    f[size_t(k)] = (m.focal_min_mm + (m.focal_max_mm - m.focal_min_mm) * rng.uniform()) * 1e-3;
  }
  std::vector<int> cell(size_t(height) * width);
  std::vector<double> r2(cell.size());
  parallel_for(size_t(height), [&](size_t y0, size_t y1) {
    for (size_t y = y0; y < y1; ++y)
      for (int x = 0; x < width; ++x) {
        double best = 1e300;
        int arg = 0;
        for (int k = 0; k < K; ++k) {
          const double dy = double(y) + 0.5 - cy[size_t(k)], dx = x + 0.5 - cx[size_t(k)], d = dy * dy + dx * dx;
          if (d < best) best = d, arg = k;
        }
        cell[y * size_t(width) + size_t(x)] = arg;
        r2[y * size_t(width) + size_t(x)] = best * pitch * pitch;  // squared distance to its centre, m^2
      }
  }, 4);

  Video psf(Shape{1, channels, height, width});
  std::vector<float> re(size_t(Ny) * Nx), im(re.size());
  for (int c = 0; c < channels; ++c) {
    const double lambda = (channels == 1 ? m.wavelength_um[1] : m.wavelength_um[c]) * 1e-6;
    std::fill(re.begin(), re.end(), 0.f);
    std::fill(im.begin(), im.end(), 0.f);
    // The field just after the mask: a thin lens per cell, phase -pi r^2 / (lambda f).
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const size_t i = size_t(y) * width + size_t(x);
        const double phi = -M_PI * r2[i] / (lambda * f[size_t(cell[i])]);
        re[size_t(y + oy) * Nx + size_t(x + ox)] = float(std::cos(phi));
        im[size_t(y + oy) * Nx + size_t(x + ox)] = float(std::sin(phi));
      }
    // Angular spectrum: multiply the spectrum by exp(i 2 pi z sqrt(1/lambda^2 - fx^2 - fy^2)),
    // dropping evanescent waves, and transform back.
    cpu_ref::fft2_complex(Ny, Nx, re.data(), im.data(), false);
    for (int ky = 0; ky < Ny; ++ky) {
      const double fy = (ky < Ny / 2 ? ky : ky - Ny) / (Ny * pitch);
      for (int kx = 0; kx < Nx; ++kx) {
        const double fx = (kx < Nx / 2 ? kx : kx - Nx) / (Nx * pitch);
        const double arg = 1.0 / (lambda * lambda) - fx * fx - fy * fy;
        const size_t i = size_t(ky) * Nx + size_t(kx);
        if (arg <= 0) {
          re[i] = im[i] = 0.f;
          continue;
        }
        const double ph = std::fmod(2 * M_PI * z * std::sqrt(arg), 2 * M_PI);
        const double hr = std::cos(ph), hi = std::sin(ph), ur = re[i], ui = im[i];
        re[i] = float(ur * hr - ui * hi);
        im[i] = float(ur * hi + ui * hr);
      }
    }
    cpu_ref::fft2_complex(Ny, Nx, re.data(), im.data(), true);
    double sum = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const size_t i = size_t(y + oy) * Nx + size_t(x + ox);
        const double v = double(re[i]) * re[i] + double(im[i]) * im[i];
        psf.at(0, c, y, x) = float(v);
        sum += v;
      }
    if (!(sum > 0)) bad_input("microlens PSF: no light reached the sensor");
    for (size_t i = 0; i < psf.shape.plane(); ++i) psf.plane(0, c)[i] = float(psf.plane(0, c)[i] / sum);
  }
  return psf;
}

}  // namespace stinr
