#include "recon/admm.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"
#include "recon/diffuser_model.hpp"
#include "core/fft_size.hpp"

namespace stinr {

Admm::Admm(Backend& be, const Video& psf, const View& y, int frames, const AdmmConfig& cfg)
    : be_(be), y_(y), cfg_(cfg) {
  const Shape& p = psf.shape;
  if (p.frames != 1 || (p.channels != 1 && p.channels != 3) || p.height < 1 || p.width < 1)
    bad_input("ADMM: the PSF must be one frame of 1 or 3 channels, got " + p.str());
  if (frames < 1) bad_input("ADMM: frames must be >= 1");
  for (float m : {cfg.mu1, cfg.mu2, cfg.mu3})
    if (!(m > 0) || !std::isfinite(m)) bad_input("ADMM: mu1, mu2 and mu3 must be finite and > 0, got " + num(m));
  if (!(cfg.tau >= 0) || !std::isfinite(cfg.tau)) bad_input("ADMM: tau must be finite and >= 0, got " + num(cfg.tau));
  if (!(cfg.quadratic_weight >= 0) || !std::isfinite(cfg.quadratic_weight))
    bad_input("ADMM: the quadratic weight must be finite and >= 0");
  if (cfg.iterations < 0) bad_input("ADMM: iterations must be >= 0");
  for (float v : psf.data)
    if (!std::isfinite(v)) bad_input("ADMM: the PSF contains NaN or Inf");
  shape_ = {frames, p.channels, p.height, p.width};
  if (y.count != shape_.count()) bad_input("ADMM: the measurement does not match " + shape_.str());
  const int planes = frames * p.channels;
  if (cfg.crop) {
    fft_ = {fft_size(2 * p.width - 1), fft_size(2 * p.height - 1), planes};
  } else {
    if (p.width % 2 || fft_size(p.width) != p.width || fft_size(p.height) != p.height)
      bad_input("ADMM without crop: " + std::to_string(p.height) + " x " + std::to_string(p.width) +
                " is not an FFT size (even, factors 2, 3, 5, 7)");
    fft_ = {p.width, p.height, planes};
  }
  const size_t n = size_t(planes) * fft_.ny * fft_.nx, half = size_t(fft_.half()) * fft_.ny;

  // H = F(h) unscaled; R = 1 / (N (mu1 |H|^2 + mu2 Lambda + mu3)), with Lambda the eigenvalues of
  // Psi^T Psi: (2 - 2 cos(2 pi ky / Py)) + (2 - 2 cos(2 pi kx / Px)); 1/N undoes the
  // unnormalised inverse FFT.
  const std::vector<float> H = psf_spectrum(psf, fft_, false);
  std::vector<float> R(half * p.channels);
  const double N = double(fft_.nx) * fft_.ny, pi = 3.14159265358979323846;
  for (int c = 0; c < p.channels; ++c)
    for (int ky = 0; ky < fft_.ny; ++ky)
      for (int kx = 0; kx < fft_.half(); ++kx) {
        const size_t k = size_t(ky) * fft_.half() + kx;
        const float* hk = H.data() + size_t(c) * fft_.plane_floats() + 2 * k;
        const double h2 = double(hk[0]) * hk[0] + double(hk[1]) * hk[1];
        const double lap = (2 - 2 * std::cos(2 * pi * ky / fft_.ny)) + (2 - 2 * std::cos(2 * pi * kx / fft_.nx));
        R[size_t(c) * half + k] = float(1 / (N * (cfg.mu1 * h2 + cfg.mu2 * lap + cfg.mu3)));
      }
  h_ = be_.alloc(H.size());
  be_.upload(*h_, H.data());
  rdiv_ = be_.alloc(R.size());
  be_.upload(*rdiv_, R.data());

  a_ = be_.alloc(fft_.floats());
  b_ = be_.alloc(fft_.floats());
  u_ = be_.alloc(2 * n);
  eta_ = be_.alloc(2 * n);
  xi_ = be_.alloc(n);
  v_ = be_.alloc(n);
  wr_ = be_.alloc(2 * n);
  out_ = be_.alloc(shape_.count());
  res_ = be_.alloc(shape_.count());
  const std::vector<float> zeros(std::max(fft_.floats(), 2 * n), 0.f);
  for (Buffer* b : {a_.get(), b_.get(), u_.get(), eta_.get(), xi_.get(), v_.get(), wr_.get()})
    be_.upload(*b, zeros.data());
  plan_ = be_.make_fft(fft_);
}

void Admm::step() {
  const uint32_t planes = uint32_t(shape_.frames * shape_.channels), ny = uint32_t(fft_.ny),
                 nx = uint32_t(fft_.nx), stride = uint32_t(fft_.row_stride());
  const uint32_t h = cfg_.crop ? uint32_t(shape_.height) : ny, w = cfg_.crop ? uint32_t(shape_.width) : nx;
  const float mu1 = cfg_.mu1, mu2 = cfg_.mu2, mu3 = cfg_.mu3;
  // a_ holds x and b_ holds M x (zero before the first step).
  be_.admm_tv({planes, ny, nx, stride, mu2, 1.f / mu2, cfg_.tau / mu2}, *a_, *u_, *eta_);
  be_.admm_v({planes, ny, nx, stride, h, w, mu1, 1.f / (1.f + mu1), 1.f / mu1}, *b_, y_, *xi_, *v_);  // b_ = q
  const bool nonneg = cfg_.prior == AdmmConfig::Prior::Nonneg;
  be_.admm_r({planes, ny, nx, stride, nonneg ? 1u : 0u, mu2, mu3, 1.f / mu3, 1.f / (mu3 + cfg_.quadratic_weight)},
             *a_, *u_, *eta_, *wr_);  // a_ = r
  plan_->forward(*a_);
  plan_->forward(*b_);
  be_.admm_xspec({planes, uint32_t(shape_.channels), uint32_t(fft_.half()), ny}, *a_, *b_, *h_, *rdiv_);
  plan_->inverse(*a_);  // x
  plan_->inverse(*b_);  // M x
  ++k_;
}

View Admm::estimate() {
  const uint32_t planes = uint32_t(shape_.frames * shape_.channels);
  be_.crop({planes, uint32_t(shape_.height), uint32_t(shape_.width), uint32_t(fft_.ny), uint32_t(fft_.row_stride())},
           *a_, *out_);
  return View(*out_);
}

double Admm::data_residual() {
  const uint32_t planes = uint32_t(shape_.frames * shape_.channels);
  // b_ holds M x of the current x; its crop is C M x.
  be_.crop({planes, uint32_t(shape_.height), uint32_t(shape_.width), uint32_t(fft_.ny), uint32_t(fft_.row_stride())},
           *b_, *res_);
  be_.axpby({uint32_t(shape_.count()), -1.f, 1.f}, y_, *res_);
  std::vector<float> r(shape_.count());
  be_.download(*res_, r.data());
  double s = 0;
  for (float v : r) s += double(v) * v;
  return 0.5 * s;
}

}  // namespace stinr
