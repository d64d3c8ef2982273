#include "inr/output_range.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace stinr {

float output_scale_from(const Video& estimate) {
  const Shape& s = estimate.shape;
  const size_t n = size_t(s.channels) * s.plane();
  float top = 0;
  std::vector<float> v(n);
  for (int f = 0; f < s.frames && n > 0; ++f) {
    // Each plane 3x3-median filtered (edges clamped): a textured object keeps its level, a
    // lone noise spike of a noisy per-frame estimate does not set the ceiling.
    for (int c = 0; c < s.channels; ++c) {
      const float* p = estimate.plane(f, c);
      for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
          float w[9];
          int k = 0;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
              w[k++] = p[size_t(std::clamp(y + dy, 0, s.height - 1)) * s.width + size_t(std::clamp(x + dx, 0, s.width - 1))];
          std::nth_element(w, w + 4, w + 9);
          v[size_t(c) * s.plane() + size_t(y) * s.width + x] = w[4];
        }
    }
    const size_t k = std::min(n - 1, size_t(0.999 * double(n)));
    std::nth_element(v.begin(), v.begin() + long(k), v.end());
    if (std::isfinite(v[k])) top = std::max(top, v[k]);
  }
  return top > 0 ? 1.5f * top : 1.f;
}

double at_ceiling(const Video& v, float ceiling) {
  if (v.data.empty() || !(ceiling > 0)) return 0;
  size_t k = 0;
  for (float x : v.data) k += x >= kCeilingLevel * ceiling;
  return double(k) / double(v.data.size());
}

}  // namespace stinr
