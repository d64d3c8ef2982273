#pragma once
// Wiener (Tikhonov) deconvolution in closed form, on the padded grid of the forward model:
//   x = argmin_x 1/2 ||M x - C^T y||^2 + lambda/2 ||x||^2 = F^-1( conj(H) F(C^T y) / (|H|^2 + lambda) ),
// cropped to the sensor window. M is the circular convolution on the grid, C^T y the
// measurement zero-padded to it (the unmeasured border is treated as measured zeros, which is
// what makes a closed form possible). With crop = false the grid is the sensor itself, and
// this is exactly the answer ADMM (recon/admm.hpp) reaches with crop = false, tau = 0 and the
// quadratic prior of weight lambda; the tests check that.
// One pad, one forward FFT, one complex multiply (existing kernels) and one inverse FFT, so
// it is the fastest baseline. lambda is relative to the PSF's energy: with ||h||_2 = 1, the
// mean of |H|^2 over the grid is 1.
#include <memory>

#include "backend/backend.hpp"
#include "core/video.hpp"

namespace stinr {

class Wiener {
 public:
  Wiener(Backend& be, const Video& psf, int frames, float lambda, bool crop = true);
  // y, x: frames x channels x H x W.
  void solve(const View& y, const View& x);
  const FftShape& grid() const { return fft_; }

 private:
  Backend& be_;
  Shape shape_;
  FftShape fft_;
  BufferPtr work_, filter_;
  std::unique_ptr<FftPlan> plan_;
};

}  // namespace stinr
