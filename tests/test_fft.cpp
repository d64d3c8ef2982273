// The CPU reference FFT against a direct DFT in double, and its round trip.
#include <cmath>
#include <complex>

#include "core/rng.hpp"
#include "cpu_ref/ops.hpp"
#include "helpers.hpp"

using namespace stinr;

TEST_CASE("cpu_ref fft2_r2c equals a direct DFT; c2r inverts it up to nx*ny") {
  for (FftShape s : {FftShape{2, 1, 1}, FftShape{6, 4, 2}, FftShape{10, 14, 1}, FftShape{30, 21, 1}}) {
    CAPTURE(s.nx);
    CAPTURE(s.ny);
    std::vector<float> data(s.floats(), 0.f), orig;
    Rng rng(7);
    for (int b = 0; b < s.batches; ++b)
      for (int y = 0; y < s.ny; ++y)
        for (int x = 0; x < s.nx; ++x) data[b * s.plane_floats() + size_t(y) * s.row_stride() + x] = rng.uniform(-1.f, 1.f);
    orig = data;
    cpu_ref::fft2_r2c(s, data.data());
    for (int b = 0; b < s.batches; ++b)
      for (int ky = 0; ky < s.ny; ++ky)
        for (int kx = 0; kx < s.half(); ++kx) {
          std::complex<double> acc = 0;
          for (int y = 0; y < s.ny; ++y)
            for (int x = 0; x < s.nx; ++x)
              acc += double(orig[b * s.plane_floats() + size_t(y) * s.row_stride() + x]) *
                     std::polar(1.0, -2 * M_PI * (double(kx) * x / s.nx + double(ky) * y / s.ny));
          const float* z = &data[b * s.plane_floats() + size_t(ky) * s.row_stride() + 2 * size_t(kx)];
          CHECK(z[0] == doctest::Approx(acc.real()).epsilon(1e-4).scale(s.nx * s.ny));
          CHECK(z[1] == doctest::Approx(acc.imag()).epsilon(1e-4).scale(s.nx * s.ny));
        }
    cpu_ref::fft2_c2r(s, data.data());
    for (int b = 0; b < s.batches; ++b)
      for (int y = 0; y < s.ny; ++y)
        for (int x = 0; x < s.nx; ++x) {
          const size_t i = b * s.plane_floats() + size_t(y) * s.row_stride() + x;
          CHECK(data[i] / float(s.nx * s.ny) == doctest::Approx(orig[i]).epsilon(1e-5).scale(1));
        }
  }
}

TEST_CASE("cpu_ref fft2_complex equals a direct DFT and round-trips") {
  const int ny = 12, nx = 10;
  std::vector<float> re(ny * nx), im(ny * nx);
  Rng rng(3);
  for (size_t i = 0; i < re.size(); ++i) re[i] = rng.uniform(-1.f, 1.f), im[i] = rng.uniform(-1.f, 1.f);
  const auto r0 = re, i0 = im;
  cpu_ref::fft2_complex(ny, nx, re.data(), im.data(), false);
  for (int ky = 0; ky < ny; ++ky)
    for (int kx = 0; kx < nx; ++kx) {
      std::complex<double> acc = 0;
      for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x)
          acc += std::complex<double>(r0[y * nx + x], i0[y * nx + x]) *
                 std::polar(1.0, -2 * M_PI * (double(kx) * x / nx + double(ky) * y / ny));
      CHECK(re[ky * nx + kx] == doctest::Approx(acc.real()).epsilon(1e-4).scale(20));
      CHECK(im[ky * nx + kx] == doctest::Approx(acc.imag()).epsilon(1e-4).scale(20));
    }
  cpu_ref::fft2_complex(ny, nx, re.data(), im.data(), true);
  for (size_t i = 0; i < re.size(); ++i) {
    CHECK(re[i] / float(ny * nx) == doctest::Approx(r0[i]).epsilon(1e-5).scale(1));
    CHECK(im[i] / float(ny * nx) == doctest::Approx(i0[i]).epsilon(1e-5).scale(1));
  }
}
