#include "io/dataset.hpp"

#include <algorithm>
#include <vector>

#include "core/error.hpp"
#include "io/image_io.hpp"

namespace stinr {
namespace {

void sum_to_one(Video& psf, const std::string& path) {
  for (int c = 0; c < psf.shape.channels; ++c) {
    double sum = 0;
    float* p = psf.plane(0, c);
    for (size_t i = 0; i < psf.shape.plane(); ++i) sum += p[i];
    if (!(sum > 0)) bad_input(path + ": PSF channel " + std::to_string(c) + " is all zero (after background subtraction?)");
    for (size_t i = 0; i < psf.shape.plane(); ++i) p[i] = float(p[i] / sum);
  }
}

}  // namespace

long clipped_values(const Video& v) {
  float top = 0;
  long at_top = 0, at_full = 0;
  for (float x : v.data) {
    if (x > top) top = x, at_top = 0;
    at_top += x == top;
    at_full += v.full_scale > 0 && x >= v.full_scale;
  }
  return std::max(at_full, at_top >= kClipPlateau && top > 0 ? at_top : 0L);
}

Video average_frames(const Video& v) {
  const Shape& s = v.shape;
  Video mean(Shape{1, s.channels, s.height, s.width});
  mean.full_scale = v.full_scale;
  const size_t n = mean.data.size();
  std::vector<double> sum(n, 0.0);
  for (int f = 0; f < s.frames; ++f)
    for (size_t i = 0; i < n; ++i) sum[i] += v.plane(f, 0)[i];
  for (size_t i = 0; i < n; ++i) mean.data[i] = float(sum[i] / s.frames);
  return mean;
}

// The sensor's bit depth where the file stores more (a 12-bit sensor's values in a 16-bit PNG):
// its full scale, for saturation, and a refusal of values it cannot hold.
void apply_bit_depth(Video& v, int bits, const std::string& path) {
  if (bits <= 0) return;
  const float top = float((1u << bits) - 1);
  for (float x : v.data)
    if (x > top)
      bad_input(path + ": holds the value " + std::to_string(long(x)) + ", above a " + std::to_string(bits) + "-bit sensor's " +
                std::to_string(long(top)) + " (the bit depth given)");
  v.full_scale = top;
}

Video prepare_psf(Video psf, const std::string& path, const PrepareOptions& opt) {
  if (psf.shape.frames < 1) bad_input(path + ": a PSF without an image");
  if (psf.shape.frames > 1) psf = average_frames(psf);  // a stack of captures of the point source
  psf = demosaic(psf, opt.bayer, path);
  subtract_background(psf, opt.bg, path);
  if (opt.bgr) psf = reverse_channels(psf);
  psf = downsample(flip(psf, opt.flip), opt.psf_downsample > 0 ? opt.psf_downsample : opt.downsample, path);
  sum_to_one(psf, path);
  return psf;
}

// The Bayer pattern of a file: the one given, or the one the file states (a DNG's CFA pattern);
// both, and they differ: refused.
Bayer pattern_of(const Video& v, Bayer given, const std::string& path) {
  if (v.cfa.empty()) return given;
  const Bayer stated = parse_bayer(v.cfa, path + "'s CFA pattern");
  if (given != Bayer::None && given != stated)
    bad_input(path + ": its CFA pattern is '" + v.cfa + "', not the Bayer pattern given");
  return stated;
}

DataPair load_pair(const std::string& psf_path, const std::string& meas_path, const PrepareOptions& given) {
  // A video is decoded whole only after its first frame has passed every check against the PSF
  // (a 235 KB FFV1 file can decode to gigabytes of frames of the wrong size).
  if (given.frame_count != 1 && is_video_file(meas_path)) {
    PrepareOptions one = given;
    one.frame_count = 1;
    (void)load_pair(psf_path, meas_path, one);
  }
  DataPair d;
  PrepareOptions opt = given;
  Video psf_raw = unpack_raw(read_image(psf_path), opt.packing, opt.raw_width, psf_path);
  d.meas = unpack_raw(read_frames(meas_path, opt.first_frame, opt.frame_count, &d.meas_frames), opt.packing, opt.raw_width,
                      meas_path);
  {  // one pattern for both: given, or stated by the files
    const Bayer p = pattern_of(psf_raw, given.bayer, psf_path), m = pattern_of(d.meas, given.bayer, meas_path);
    if (p != m)
      bad_input((psf_raw.cfa.empty() ? meas_path + " is a raw mosaic ('" + d.meas.cfa + "') but " + psf_path
                                     : psf_path + " is a raw mosaic ('" + psf_raw.cfa + "') but " + meas_path) +
                " is not marked as one: give the Bayer pattern if both are");
    if (given.bayer == Bayer::None && p != Bayer::None) d.bayer_from_file = psf_raw.cfa.empty() ? d.meas.cfa : psf_raw.cfa;
    opt.bayer = p;
  }
  {
    apply_bit_depth(psf_raw, opt.bit_depth, psf_path);
    d.psf_saturated = clipped_values(psf_raw);
    d.psf_frames = psf_raw.shape.frames;
    d.psf = prepare_psf(std::move(psf_raw), psf_path, opt);
  }
  apply_bit_depth(d.meas, opt.bit_depth, meas_path);
  Video clipped;
  if (d.meas.full_scale > 0) {
    clipped = Video(d.meas.shape, 1.f);
    bool any = false;
    for (size_t i = 0; i < d.meas.data.size(); ++i)
      if (d.meas.data[i] >= d.meas.full_scale) clipped.data[i] = 0.f, any = true;
    if (!any) clipped = Video();
  }
  // A dark frame is the sensor's own (a mosaic where the data are): subtracted before the
  // demosaic, which the saturation mask goes through too.
  if (!opt.dark.empty()) {
    const Video dark = unpack_raw(read_image(opt.dark), opt.packing, opt.raw_width, opt.dark);
    subtract_frame(d.meas, dark, meas_path, "the dark frame " + opt.dark);
  }
  d.meas = demosaic(d.meas, opt.bayer, meas_path);
  if (!clipped.data.empty()) clipped = demosaic_mask(clipped, opt.bayer, meas_path);
  subtract_background(d.meas, opt.bg, meas_path);
  auto geometry = [&](const Video& v) { return downsample(flip(opt.bgr ? reverse_channels(v) : v, opt.flip), opt.downsample, meas_path); };
  d.meas = geometry(d.meas);
  if (!clipped.data.empty()) {  // a downsampled value is kept only when every pixel in its box is
    d.weights = geometry(clipped);
    for (float& v : d.weights.data) {
      v = v > 1.f - 1e-6f ? 1.f : 0.f;
      d.saturated += v == 0.f;
    }
  }
  const Shape& m = d.meas.shape;
  {  // A PSF an integer multiple k of the measurements (a finer PSF capture): downsampled by k.
    const Shape& q = d.psf.shape;
    const int k = q.height / std::max(1, m.height);
    if (k > 1 && q.height == k * m.height && q.width == k * m.width) {
      d.psf = downsample(d.psf, k, psf_path);
      sum_to_one(d.psf, psf_path);
      d.psf_resized = k;
    }
  }
  const Shape& p = d.psf.shape;
  if (p.height != m.height || p.width != m.width)
    bad_input("PSF " + psf_path + " is " + std::to_string(p.height) + "x" + std::to_string(p.width) +
              " but measurement " + meas_path + " is " + std::to_string(m.height) + "x" + std::to_string(m.width) +
              " (after downsampling by " + std::to_string(opt.downsample) +
              "): they must be the same size, or the PSF an integer multiple of it (or give --psf-downsample)");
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
