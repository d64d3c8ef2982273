#include "core/display.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace stinr {

float display_scale(const Video& v, const Display& d) {
  if (v.data.empty()) return 1.f;
  std::vector<float> x(v.data);
  const double q = std::clamp(d.clip_percentile, 0.0, 100.0) / 100.0;
  const size_t k = std::min(x.size() - 1, size_t(std::ceil(q * double(x.size()))) - (q > 0 ? 1 : 0));
  std::nth_element(x.begin(), x.begin() + long(k), x.end());
  const float p = x[k];
  return p > 0 && std::isfinite(p) ? 1.f / p : 1.f;
}

Video display_frames(const Video& v, const Display& d, float* scale) {
  const float s = display_scale(v, d);
  if (scale) *scale = s;
  Video out = v;
  const double inv = 1.0 / d.gamma;
  for (float& x : out.data) {
    const float u = std::isfinite(x) ? std::clamp(x * s, 0.f, 1.f) : 0.f;
    x = d.gamma == 1 ? u : float(std::pow(double(u), inv));
  }
  return out;
}

}  // namespace stinr
