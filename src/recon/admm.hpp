#pragma once
// ADMM for DiffuserCam (Antipa et al. 2018, "DiffuserCam: lensless single-exposure 3D imaging",
// as in the DiffuserCam tutorial's ADMM notebook): on the padded grid P = Py x Px of the
// forward model,
//   min_x 1/2 ||C M x - y||^2 + tau ||Psi x||_1 + g(x),
// M the circular convolution with the PSF on P, C the crop to the sensor (the top-left
// H x W, where DiffuserModel keeps the image too), Psi circular forward differences
// (anisotropic TV), and g the indicator of x >= 0 or, to check against closed forms, the
// quadratic wt/2 ||x||^2. Split as u = Psi x, v = M x, w = x with scaled duals eta, xi, rho:
//   u = soft(Psi x + eta/mu2, tau/mu2)          v = (C^T C + mu1)^-1 (xi + mu1 M x + C^T y)
//   w = max(rho/mu3 + x, 0)                     x = (mu1 M^T M + mu2 Psi^T Psi + mu3)^-1 r,
//   r = (mu3 w - rho) + Psi^T(mu2 u - eta) + M^T(mu1 v - xi)     (diagonal in Fourier)
//   xi += mu1 (M x - v), eta += mu2 (Psi x - u), rho += mu3 (x - w).
// Each iteration is three fused kernels (admm_tv, admm_v, admm_r), two forward FFTs, one
// fused spectral kernel (admm_xspec, which also forms M x's spectrum) and two inverse FFTs;
// the duals are updated at the start of the next iteration, where they are needed.
//
// Defaults are the tutorial's, for its units: a PSF of unit L2 norm and measurements of unit
// L2 norm per frame (the driver scales them so). No step size: ADMM converges for any
// positive mu; the mu set its speed. An algorithm object: no I/O.
#include "backend/backend.hpp"
#include "core/video.hpp"

namespace stinr {

struct AdmmConfig {
  float mu1 = 1e-6f, mu2 = 1e-5f, mu3 = 4e-5f, tau = 1e-4f;
  enum class Prior { Nonneg, Quadratic } prior = Prior::Nonneg;
  float quadratic_weight = 0;  // wt, for Prior::Quadratic
  // false: the sensor is the whole grid (C = I) and M is circular on H x W itself, which then
  // must be an FFT size; the model of the closed-form Wiener filter (recon/wiener.hpp).
  bool crop = true;
  int iterations = 100;
};

class Admm {
 public:
  // psf: one frame, channels as y. y: frames x channels x H x W on the backend (sensor size).
  Admm(Backend& be, const Video& psf, const View& y, int frames, const AdmmConfig& cfg);
  void step();
  bool done() const { return k_ >= cfg_.iterations; }
  int iteration() const { return k_; }
  // The current x cropped to the sensor window (frames x channels x H x W).
  View estimate();
  // 1/2 ||C M x - y||^2 of the current estimate (downloads one image: call it sparingly).
  double data_residual();
  Shape shape() const { return shape_; }
  const FftShape& grid() const { return fft_; }

 private:
  Backend& be_;
  View y_;
  AdmmConfig cfg_;
  Shape shape_;
  FftShape fft_;
  int k_ = 0;
  BufferPtr a_, b_, u_, eta_, xi_, v_, wr_, h_, rdiv_, out_, res_;
  std::unique_ptr<FftPlan> plan_;
};

}  // namespace stinr
