#include "core/preprocess.hpp"

#include <cmath>
#include <cstdlib>

#include "core/error.hpp"

namespace stinr {

Background parse_background(const std::string& s) {
  if (s == "none" || s.empty()) return {};
  if (s == "corner") return {Background::Corner, 0};
  char* end = nullptr;
  const float v = std::strtof(s.c_str(), &end);
  if (end == s.c_str() || *end || !std::isfinite(v) || v < 0)
    bad_input("--bg '" + s + "': expected none, corner or a non-negative number");
  return {Background::Value, v};
}

void subtract_background(Video& v, const Background& bg, const std::string& what) {
  if (bg.mode == Background::None) return;
  const Shape& s = v.shape;
  if (bg.mode == Background::Corner && (s.height < 15 || s.width < 15))
    bad_input(what + ": --bg corner needs at least 15x15 pixels, image is " + std::to_string(s.height) + "x" +
              std::to_string(s.width));
  for (int f = 0; f < s.frames; ++f)
    for (int c = 0; c < s.channels; ++c) {
      double b = bg.value;
      if (bg.mode == Background::Corner) {
        b = 0;
        for (int y = 5; y < 15; ++y)
          for (int x = 5; x < 15; ++x) b += v.at(f, c, y, x);
        b /= 100.0;
      }
      float* p = v.plane(f, c);
      for (size_t i = 0; i < s.plane(); ++i) p[i] = std::max(0.f, float(double(p[i]) - b));
    }
}

void check_downsample_factor(int factor, const std::string& what) {
  if (factor < 1 || (factor & (factor - 1)) || factor > 64)
    bad_input(what + ": must be a power of two from 1 to 64");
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
