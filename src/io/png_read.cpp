// PNG reader on stb_image (8- and 16-bit).
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_NO_STDIO_WARNINGS
#include <stb/stb_image.h>

#include <filesystem>
#include <memory>

#include "core/error.hpp"
#include "io/readers.hpp"

namespace stinr::io {

Video read_png(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) bad_input(path + ": cannot open");
  std::unique_ptr<FILE, int (*)(FILE*)> guard(f, &std::fclose);
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_file(f, &w, &h, &comp)) bad_input(path + ": not a readable PNG (" + stbi_failure_reason() + ")");
  const bool sixteen = stbi_is_16_bit_from_file(f);
  const int channels = (comp == 1 || comp == 2) ? 1 : 3;  // alpha is dropped
  std::error_code fec;
  const auto file_bytes = std::filesystem::file_size(path, fec);
  if (!fec)
    check_size_claim(path, double(w) * h * comp * (sixteen ? 2 : 1), double(file_bytes), true,
                     "PNG header claims " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
  Video v(Shape{1, channels, h, w});
  v.full_scale = sixteen ? 65535.f : 255.f;
  auto copy = [&](auto* px) {
    if (!px) bad_input(path + ": corrupt PNG (" + std::string(stbi_failure_reason()) + ")");
    for (int c = 0; c < channels; ++c)
      for (size_t i = 0; i < v.shape.plane(); ++i) v.data[size_t(c) * v.shape.plane() + i] = float(px[i * size_t(comp) + size_t(c)]);
    stbi_image_free(px);
  };
  if (sixteen)
    copy(stbi_load_from_file_16(f, &w, &h, &comp, 0));
  else
    copy(stbi_load_from_file(f, &w, &h, &comp, 0));
  return v;
}

}  // namespace stinr::io
