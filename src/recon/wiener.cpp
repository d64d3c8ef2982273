#include "recon/wiener.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"
#include "recon/diffuser_model.hpp"
#include "core/fft_size.hpp"

namespace stinr {

Wiener::Wiener(Backend& be, const Video& psf, int frames, float lambda, bool crop) : be_(be) {
  const Shape& p = psf.shape;
  if (p.frames != 1 || (p.channels != 1 && p.channels != 3) || p.height < 1 || p.width < 1)
    bad_input("Wiener: the PSF must be one frame of 1 or 3 channels, got " + p.str());
  if (frames < 1) bad_input("Wiener: frames must be >= 1");
  if (!(lambda > 0) || !std::isfinite(lambda)) bad_input("Wiener: lambda must be finite and > 0, got " + num(lambda));
  for (float v : psf.data)
    if (!std::isfinite(v)) bad_input("Wiener: the PSF contains NaN or Inf");
  shape_ = {frames, p.channels, p.height, p.width};
  const int planes = frames * p.channels;
  if (crop) {
    fft_ = {fft_size(2 * p.width - 1), fft_size(2 * p.height - 1), planes, p.height, p.width};
  } else {
    if (p.width % 2 || fft_size(p.width) != p.width || fft_size(p.height) != p.height)
      bad_input("Wiener without crop: " + std::to_string(p.height) + " x " + std::to_string(p.width) +
                " is not an FFT size (even, factors 2, 3, 5, 7)");
    fft_ = {p.width, p.height, planes};
  }
  // G = conj(H) / (|H|^2 + lambda) / N in double, N undoing the unnormalised inverse FFT.
  std::vector<float> G = psf_spectrum(psf, fft_, false);
  const double N = double(fft_.nx) * fft_.ny;
  for (size_t k = 0; k < G.size(); k += 2) {
    const double re = G[k], im = G[k + 1], d = N * (re * re + im * im + lambda);
    G[k] = float(re / d);
    G[k + 1] = float(-im / d);
  }
  filter_ = be_.alloc(G.size());
  be_.upload(*filter_, G.data());
  work_ = be_.alloc(fft_.floats());
  plan_ = be_.make_fft(fft_);
}

void Wiener::solve(const View& y, const View& x) {
  if (y.count != shape_.count() || x.count != shape_.count()) bad_input("Wiener: y and x must be " + shape_.str());
  const uint32_t planes = uint32_t(shape_.frames * shape_.channels);
  const uint32_t h = uint32_t(shape_.height), w = uint32_t(shape_.width);
  be_.pad({planes, h, w, uint32_t(fft_.ny), uint32_t(fft_.row_stride())}, y, *work_);
  plan_->forward(*work_);
  be_.cmul({planes, uint32_t(shape_.channels), uint32_t(fft_.half()), uint32_t(fft_.ny), 0u}, *work_, *filter_);
  plan_->inverse(*work_);
  be_.crop({planes, h, w, uint32_t(fft_.ny), uint32_t(fft_.row_stride())}, *work_, x);
}

}  // namespace stinr
