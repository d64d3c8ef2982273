#include "recon/diffuser_model.hpp"

#include <cmath>

#include "core/error.hpp"
#include "cpu_ref/ops.hpp"
#include "core/fft_size.hpp"

namespace stinr {

std::vector<float> psf_spectrum(const Video& psf, const FftShape& s, bool fold_inverse_scale) {
  const Shape& p = psf.shape;
  FftShape one = s;
  one.batches = p.channels;
  one.data_h = one.data_w = 0;  // the shifted PSF fills the whole plane
  std::vector<float> k(one.floats(), 0.f);
  const int cy = p.height / 2, cx = p.width / 2;
  const float scale = fold_inverse_scale ? 1.f / (float(s.nx) * float(s.ny)) : 1.f;
  for (int c = 0; c < p.channels; ++c) {
    float* plane = k.data() + size_t(c) * one.plane_floats();
    for (int y = 0; y < p.height; ++y) {
      const int ty = ((y - cy) % s.ny + s.ny) % s.ny;
      for (int x = 0; x < p.width; ++x) {
        const int tx = ((x - cx) % s.nx + s.nx) % s.nx;
        plane[size_t(ty) * one.row_stride() + size_t(tx)] = psf.at(0, c, y, x) * scale;
      }
    }
  }
  cpu_ref::fft2_r2c(one, k.data());
  return k;
}

DiffuserModel::DiffuserModel(Backend& be, const Video& psf, int frames) : be_(be) {
  const Shape& p = psf.shape;
  if (p.frames != 1) bad_input("diffuser model: the PSF must be a single frame, got " + std::to_string(p.frames));
  if (p.channels != 1 && p.channels != 3)
    bad_input("diffuser model: the PSF must have 1 or 3 channels, got " + std::to_string(p.channels));
  if (p.height < 1 || p.width < 1) bad_input("diffuser model: empty PSF");
  if (frames < 1) bad_input("diffuser model: frames must be >= 1, got " + std::to_string(frames));
  for (float v : psf.data)
    if (!std::isfinite(v)) bad_input("diffuser model: the PSF contains NaN or Inf");
  shape_ = {frames, p.channels, p.height, p.width};
  // pad() leaves the data in the top-left H x W and the crop keeps only that window.
  fft_ = {fft_size(2 * p.width - 1), fft_size(2 * p.height - 1), frames * p.channels, p.height, p.width};
  const std::vector<float> k = psf_spectrum(psf, fft_);
  kernel_ = be_.alloc(k.size());
  be_.upload(*kernel_, k.data());
  work_ = be_.alloc(fft_.floats());
  plan_ = be_.make_fft(fft_);
}

void DiffuserModel::convolve(const View& in, const View& out, bool conjugate) {
  const uint32_t planes = uint32_t(shape_.frames * shape_.channels);
  be_.pad({planes, uint32_t(shape_.height), uint32_t(shape_.width), uint32_t(fft_.ny), uint32_t(fft_.row_stride())},
          in, *work_);
  plan_->forward(*work_);
  be_.cmul({planes, uint32_t(shape_.channels), uint32_t(fft_.half()), uint32_t(fft_.ny), conjugate ? 1u : 0u}, *work_,
           *kernel_);
  plan_->inverse(*work_);
  be_.crop({planes, uint32_t(shape_.height), uint32_t(shape_.width), uint32_t(fft_.ny), uint32_t(fft_.row_stride())},
           *work_, out);
}

}  // namespace stinr
