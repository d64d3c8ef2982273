#include "io/dataset.hpp"

#include "core/error.hpp"
#include "io/image_io.hpp"

namespace stinr {

Video prepare_psf(Video psf, const std::string& path, const PrepareOptions& opt) {
  if (psf.shape.frames != 1)
    bad_input(path + ": a PSF must be a single image, got " + std::to_string(psf.shape.frames) + " frames");
  subtract_background(psf, opt.bg, path);
  psf = downsample(psf, opt.downsample, path);
  for (int c = 0; c < psf.shape.channels; ++c) {
    double sum = 0;
    const float* p = psf.plane(0, c);
    for (size_t i = 0; i < psf.shape.plane(); ++i) sum += p[i];
    if (!(sum > 0)) bad_input(path + ": PSF channel " + std::to_string(c) + " is all zero (after background subtraction?)");
    float* q = psf.plane(0, c);
    for (size_t i = 0; i < psf.shape.plane(); ++i) q[i] = float(q[i] / sum);
  }
  return psf;
}

DataPair load_pair(const std::string& psf_path, const std::string& meas_path, const PrepareOptions& opt) {
  DataPair d;
  d.psf = prepare_psf(read_image(psf_path), psf_path, opt);
  d.meas = read_frames(meas_path);
  Video clipped;
  if (d.meas.full_scale > 0) {
    clipped = Video(d.meas.shape, 1.f);
    bool any = false;
    for (size_t i = 0; i < d.meas.data.size(); ++i)
      if (d.meas.data[i] >= d.meas.full_scale) clipped.data[i] = 0.f, any = true;
    if (!any) clipped = Video();
  }
  subtract_background(d.meas, opt.bg, meas_path);
  d.meas = downsample(d.meas, opt.downsample, meas_path);
  if (!clipped.data.empty()) {  // a downsampled value is kept only when every pixel in its box is
    d.weights = downsample(clipped, opt.downsample, meas_path);
    for (float& v : d.weights.data) {
      v = v > 1.f - 1e-6f ? 1.f : 0.f;
      d.saturated += v == 0.f;
    }
  }
  const Shape &p = d.psf.shape, &m = d.meas.shape;
  if (p.height != m.height || p.width != m.width)
    bad_input("PSF " + psf_path + " is " + std::to_string(p.height) + "x" + std::to_string(p.width) +
              " but measurement " + meas_path + " is " + std::to_string(m.height) + "x" + std::to_string(m.width) +
              " (after downsampling by " + std::to_string(opt.downsample) + "): they must be the same size");
  if (p.channels != m.channels) {
    if (p.channels != 1)
      bad_input("PSF " + psf_path + " has " + std::to_string(p.channels) + " channels but measurement " + meas_path +
                " has " + std::to_string(m.channels) + ": give a mono PSF or one channel per measurement channel");
    Video rgb(Shape{1, m.channels, p.height, p.width});
    for (int c = 0; c < m.channels; ++c) std::copy(d.psf.plane(0, 0), d.psf.plane(0, 0) + p.plane(), rgb.plane(0, c));
    d.psf = std::move(rgb);
  }
  return d;
}

}  // namespace stinr
