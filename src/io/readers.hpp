#pragma once
// Per-format readers behind read_image (io/image_io.hpp).
#include <string>

#include "core/video.hpp"

namespace stinr::io {

Video read_png(const std::string& path);
Video read_tiff(const std::string& path);
Video read_npy(const std::string& path);

}  // namespace stinr::io
