#include "core/video.hpp"

#include <algorithm>

namespace stinr {
std::string Shape::str() const {
  return std::to_string(frames) + "x" + std::to_string(channels) + "x" + std::to_string(height) +
         "x" + std::to_string(width);
}
float max_value(const Video& v) {
  float m = 0;
  for (float x : v.data) m = std::max(m, x);
  return m;
}

}  // namespace stinr
