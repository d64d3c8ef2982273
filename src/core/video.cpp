#include "core/video.hpp"

namespace stinr {
std::string Shape::str() const {
  return std::to_string(frames) + "x" + std::to_string(channels) + "x" + std::to_string(height) +
         "x" + std::to_string(width);
}
}  // namespace stinr
