#include "core/preprocess.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"

namespace stinr {

Background parse_background(const std::string& s, const std::string& name) {
  if (s == "none") return {};
  if (s == "corner") return region_background(5, 15, 5, 15);
  char* end = nullptr;
  const float v = std::strtof(s.c_str(), &end);
  // Decimal only, as every number stinr reads: strtof would also take "0x10" (16) and " 5".
  const bool decimal = !s.empty() && s.find_first_of("xXpP") == std::string::npos && !std::isspace(static_cast<unsigned char>(s.front()));
  if (end == s.c_str() || *end || !decimal || !std::isfinite(v) || v < 0)
    bad_input(name + " '" + s + "': expected none, corner or a non-negative number");
  return {Background::Value, v};
}

Background region_background(int r0, int r1, int c0, int c1, const std::string& name) {
  if (r0 < 0 || r1 <= r0 || c0 < 0 || c1 <= c0)
    bad_input(name + " " + std::to_string(r0) + " " + std::to_string(r1) + " " + std::to_string(c0) + " " +
              std::to_string(c1) + ": expected rows R0 < R1 and columns C0 < C1, all >= 0 (end exclusive)");
  Background b;
  b.mode = Background::Region, b.r0 = r0, b.r1 = r1, b.c0 = c0, b.c1 = c1;
  return b;
}

void subtract_background(Video& v, const Background& bg, const std::string& what) {
  if (bg.mode == Background::None) return;
  const Shape& s = v.shape;
  if (bg.mode == Background::Region && (s.height < bg.r1 || s.width < bg.c1))
    bad_input(what + ": the background region (rows " + std::to_string(bg.r0) + "-" + std::to_string(bg.r1 - 1) + ", columns " +
              std::to_string(bg.c0) + "-" + std::to_string(bg.c1 - 1) + ") needs at least " + std::to_string(bg.r1) + "x" +
              std::to_string(bg.c1) + " pixels, image is " + std::to_string(s.height) + "x" + std::to_string(s.width));
  for (int f = 0; f < s.frames; ++f)
    for (int c = 0; c < s.channels; ++c) {
      double b = bg.value;
      if (bg.mode == Background::Region) {
        b = 0;
        for (int y = bg.r0; y < bg.r1; ++y)
          for (int x = bg.c0; x < bg.c1; ++x) b += v.at(f, c, y, x);
        b /= double(bg.r1 - bg.r0) * double(bg.c1 - bg.c0);
      }
      float* p = v.plane(f, c);
      for (size_t i = 0; i < s.plane(); ++i) p[i] = std::max(0.f, float(double(p[i]) - b));
    }
}

void subtract_frame(Video& v, const Video& dark, const std::string& what, const std::string& dark_what) {
  const Shape& s = v.shape;
  const Shape& d = dark.shape;
  if (d.frames != 1 || d.channels != s.channels || d.height != s.height || d.width != s.width)
    bad_input(dark_what + " is " + d.str() + " but " + what + " has frames of " + std::to_string(s.channels) + " x " +
              std::to_string(s.height) + " x " + std::to_string(s.width) + ": a dark frame must be one frame of that size");
  for (int f = 0; f < s.frames; ++f)
    for (int c = 0; c < s.channels; ++c) {
      float* p = v.plane(f, c);
      const float* q = dark.plane(0, c);
      for (size_t i = 0; i < s.plane(); ++i) p[i] = std::max(0.f, p[i] - q[i]);
    }
}

Flip parse_flip(const std::string& s, const std::string& name) {
  if (s == "none" || s.empty()) return Flip::None;
  if (s == "ud") return Flip::UpDown;
  if (s == "lr") return Flip::LeftRight;
  if (s == "both") return Flip::Both;
  bad_input(name + " '" + s + "': expected none, ud, lr or both");
}

Video flip(const Video& v, Flip f) {
  if (f == Flip::None) return v;
  const Shape& s = v.shape;
  const bool ud = f == Flip::UpDown || f == Flip::Both, lr = f == Flip::LeftRight || f == Flip::Both;
  Video out(s);
  out.full_scale = v.full_scale;
  for (int fr = 0; fr < s.frames; ++fr)
    for (int c = 0; c < s.channels; ++c)
      for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x)
          out.at(fr, c, y, x) = v.at(fr, c, ud ? s.height - 1 - y : y, lr ? s.width - 1 - x : x);
  return out;
}

Video reverse_channels(const Video& v) {
  const Shape& s = v.shape;
  Video out = v;
  for (int f = 0; f < s.frames; ++f)
    for (int c = 0; c < s.channels; ++c)
      std::copy(v.plane(f, s.channels - 1 - c), v.plane(f, s.channels - 1 - c) + s.plane(), out.plane(f, c));
  return out;
}

RawPacking parse_raw_packing(const std::string& s, const std::string& name) {
  if (s == "none" || s.empty()) return RawPacking::None;
  if (s == "csi2p10") return RawPacking::Csi2p10;
  if (s == "csi2p12") return RawPacking::Csi2p12;
  bad_input(name + " '" + s + "': expected none, csi2p10 or csi2p12 (the Raspberry Pi's packed 10- or 12-bit raw)");
}

Video unpack_raw(const Video& bytes, RawPacking packing, int width, const std::string& what) {
  if (packing == RawPacking::None) return bytes;
  const Shape& s = bytes.shape;
  const bool ten = packing == RawPacking::Csi2p10;
  const int group_px = ten ? 4 : 2, group_bytes = ten ? 5 : 3, bits = ten ? 10 : 12;
  if (s.channels != 1 || bytes.full_scale != 255.f)
    bad_input(what + ": packed raw is one channel of bytes (a uint8 .npy or an 8-bit grey image), this is " + s.str() +
              (bytes.full_scale == 255.f ? "" : bytes.full_scale > 0 ? " of up to " + std::to_string(long(bytes.full_scale)) : " of floats"));
  const int whole = s.width / group_bytes * group_px;
  const int W = width > 0 ? width : whole;
  if (W < 1 || W > whole)
    bad_input(what + ": a row of " + std::to_string(s.width) + " bytes holds " + std::to_string(whole) + " " + std::to_string(bits) +
              "-bit pixels, not the " + std::to_string(W) + " asked for");
  Video out(Shape{s.frames, 1, s.height, W});
  out.full_scale = float((1 << bits) - 1);
  for (int f = 0; f < s.frames; ++f)
    for (int y = 0; y < s.height; ++y) {
      const float* row = bytes.plane(f, 0) + size_t(y) * s.width;
      float* o = out.plane(f, 0) + size_t(y) * W;
      for (int x = 0; x < W; ++x) {
        const int g = x / group_px, k = x % group_px;
        const unsigned high = unsigned(row[g * group_bytes + k]), low = unsigned(row[g * group_bytes + group_px]);
        o[x] = float(ten ? (high << 2) | ((low >> (2 * k)) & 3u) : (high << 4) | ((low >> (4 * k)) & 15u));
      }
    }
  return out;
}

Bayer parse_bayer(const std::string& s, const std::string& name) {
  if (s == "none" || s.empty()) return Bayer::None;
  if (s == "rggb") return Bayer::RGGB;
  if (s == "bggr") return Bayer::BGGR;
  if (s == "grbg") return Bayer::GRBG;
  if (s == "gbrg") return Bayer::GBRG;
  bad_input(name + " '" + s + "': expected none, rggb, bggr, grbg or gbrg (the colour filter's 2x2 pattern from the top-left pixel)");
}

namespace {

// Where a pattern's red and blue sit in its 2x2 block (row, column); the greens fill the rest.
struct BayerSites {
  int ry, rx, by, bx;
};
BayerSites sites(Bayer p) {
  switch (p) {
    case Bayer::RGGB: return {0, 0, 1, 1};
    case Bayer::BGGR: return {1, 1, 0, 0};
    case Bayer::GRBG: return {0, 1, 1, 0};
    default: return {1, 0, 0, 1};  // GBRG
  }
}

// Each 2x2 block into red, green and blue by `combine(r, g1, g2, b)`.
template <class Combine>
Video per_block(const Video& raw, Bayer pattern, const std::string& what, Combine combine) {
  const Shape& s = raw.shape;
  if (s.channels != 1)
    bad_input(what + ": a Bayer mosaic has one channel, this has " + std::to_string(s.channels) + " (already demosaiced?)");
  if (s.height < 2 || s.width < 2) bad_input(what + ": a Bayer mosaic of " + std::to_string(s.height) + "x" + std::to_string(s.width) + " holds no 2x2 block");
  const BayerSites t = sites(pattern);
  const int H = s.height / 2, W = s.width / 2;
  // The greens are the two sites that are neither red nor blue: (ry, 1 - rx) and (1 - ry, rx).
  Video out(Shape{s.frames, 3, H, W});
  out.full_scale = raw.full_scale;
  for (int f = 0; f < s.frames; ++f)
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        auto at = [&](int dy, int dx) { return raw.at(f, 0, 2 * y + dy, 2 * x + dx); };
        float rgb[3];
        combine(at(t.ry, t.rx), at(t.ry, 1 - t.rx), at(1 - t.ry, t.rx), at(t.by, t.bx), rgb);
        for (int c = 0; c < 3; ++c) out.at(f, c, y, x) = rgb[c];
      }
  return out;
}

}  // namespace

Video demosaic(const Video& raw, Bayer pattern, const std::string& what) {
  if (pattern == Bayer::None) return raw;
  return per_block(raw, pattern, what, [](float r, float g1, float g2, float b, float* o) {
    o[0] = r, o[1] = float(0.5 * (double(g1) + double(g2))), o[2] = b;
  });
}

Video demosaic_mask(const Video& mask, Bayer pattern, const std::string& what) {
  if (pattern == Bayer::None) return mask;
  return per_block(mask, pattern, what, [](float r, float g1, float g2, float b, float* o) {
    o[0] = r, o[1] = std::min(g1, g2), o[2] = b;
  });
}

void check_downsample_factor(int factor, const std::string& what) {
  if (factor < 1 || factor > 64) bad_input(what + ": must be an integer from 1 to 64");
}

Video downsample(const Video& v, int factor, const std::string& what) {
  check_downsample_factor(factor, what + ": downsampling factor " + std::to_string(factor));
  if (factor == 1) return v;
  const Shape& s = v.shape;
  Shape o{s.frames, s.channels, s.height / factor, s.width / factor};
  if (o.height < 1 || o.width < 1)
    bad_input(what + ": " + std::to_string(s.height) + "x" + std::to_string(s.width) + " is too small to downsample by " +
              std::to_string(factor));
  Video out(o);
  const double inv = 1.0 / (double(factor) * factor);
  for (int f = 0; f < s.frames; ++f)
    for (int c = 0; c < s.channels; ++c)
      for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
          double acc = 0;
          for (int dy = 0; dy < factor; ++dy)
            for (int dx = 0; dx < factor; ++dx) acc += v.at(f, c, y * factor + dy, x * factor + dx);
          out.at(f, c, y, x) = float(acc * inv);
        }
  return out;
}

Norm parse_norm(const std::string& s) {
  if (s == "none") return Norm::None;
  if (s == "max") return Norm::Max;
  if (s == "l2") return Norm::L2;
  if (s == "sum") return Norm::Sum;
  bad_input("normalisation '" + s + "': expected none, max, l2 or sum");
}

float normalise(Video& v, Norm n, const std::string& what) {
  if (n == Norm::None) return 1.f;
  double m = 0;
  for (float x : v.data) {
    if (n == Norm::Max) m = std::max(m, double(std::fabs(x)));
    else if (n == Norm::L2) m += double(x) * x;
    else m += x;
  }
  if (n == Norm::L2) m = std::sqrt(m);
  if (!(m > 0) || !std::isfinite(m)) bad_input(what + ": cannot normalise data that are all zero (after background subtraction?)");
  const float scale = float(1.0 / m);
  for (float& x : v.data) x *= scale;
  return scale;
}

}  // namespace stinr
