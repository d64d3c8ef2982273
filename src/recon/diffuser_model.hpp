#pragma once
// The DiffuserCam forward model y = crop(h * pad(x)) as a linear operator.
//
// Scene and sensor have the same size H x W (as in LenslessPiCam). The PSF h (one plane per
// channel, H x W) is taken with its centre pixel (H/2, W/2) as the origin: a point at scene
// pixel j lights sensor pixel i with weight h[i - j + centre]. The convolution is linear, not
// circular: x is zero-padded to Py x Px = fft_size(2H-1) x fft_size(2W-1), so no wrapped
// term reaches the cropped window. All frames x channels planes go through one batched FFT
// plan; channel c of every frame uses PSF plane c.
//
//   apply:    y = crop(F^-1 (K . F pad(x)))
//   adjoint:  x = crop(F^-1 (conj(K) . F pad(y)))     (pad is crop's adjoint)
// K = F(shifted h) / (Px Py) is computed once on the host with the CPU FFT, so both backends
// multiply by the same spectrum and the 1/(Px Py) of the unnormalised inverse is folded in.
#include <memory>

#include "recon/operator.hpp"

namespace stinr {

class DiffuserModel final : public LinearOperator {
 public:
  // psf: frames == 1, channels 1 or 3, finite values. frames: frames per apply.
  DiffuserModel(Backend& be, const Video& psf, int frames);
  std::string name() const override { return "diffuser"; }
  Shape domain() const override { return shape_; }
  Shape range() const override { return shape_; }
  Backend& backend() override { return be_; }
  const FftShape& fft_shape() const { return fft_; }

 protected:
  void apply_impl(const View& x, const View& y) override { convolve(x, y, false); }
  void adjoint_impl(const View& y, const View& x) override { convolve(y, x, true); }

 private:
  void convolve(const View& in, const View& out, bool conjugate);
  Backend& be_;
  Shape shape_;
  FftShape fft_;
  BufferPtr work_, kernel_;
  std::unique_ptr<FftPlan> plan_;
};

// The PSF spectrum K on the host: channels planes in the packed layout of `s` (batches and
// data window ignored), the PSF's centre pixel at the origin. With fold_inverse_scale,
// K = F(h) / (nx ny), else K = F(h). Shared by the ADMM and Wiener solvers and the benchmark.
std::vector<float> psf_spectrum(const Video& psf, const FftShape& s, bool fold_inverse_scale = true);

}  // namespace stinr
