// PNG reader on stb_image (8- and 16-bit).
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_NO_STDIO_WARNINGS
#include <stb/stb_image.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/error.hpp"
#include "io/durable_file.hpp"
#include "io/readers.hpp"

namespace stinr::io {

namespace {

// stb_image's reason for its last failure; it can be null (a corrupt zlib stream), which
// std::string may not be built from.
std::string stb_reason() {
  const char* r = stbi_failure_reason();
  return r && *r ? r : "damaged data";
}

uint32_t be32(const unsigned char* p) { return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]; }

// stb_image trusts each chunk's length field and grows its buffer to it before reading, so a
// 100-byte file whose IDAT claims 2 GB allocates 2 GB (found by tools/fuzz). Every chunk's length
// is checked against the bytes that follow it before stb sees the file, and its CRC-32 (over its
// type and data), which stb does not check: a flipped bit in a chunk is named, not decoded.
void check_chunks(const std::string& path, const std::vector<unsigned char>& b) {
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 8 || !std::equal(sig, sig + 8, b.begin())) bad_input(path + ": not a readable PNG (no PNG signature)");
  size_t at = 8;
  while (at + 8 <= b.size()) {
    const uint64_t len = be32(&b[at]);
    std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    for (char& c : type)
      if (c < 0x20 || c > 0x7e) c = '?';
    if (len + 12 > b.size() - at)
      bad_input(path + ": corrupt PNG (chunk '" + type + "' at byte " + std::to_string(at) + " claims " +
                std::to_string(len) + " bytes, more than the " + std::to_string(b.size() - at - 8) + " left in the file)");
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION  // fuzz builds (tools/fuzz) reach the decoder
    const uint32_t stated = be32(&b[at + 8 + size_t(len)]), crc = crc32_of(&b[at + 4], size_t(len) + 4);
    if (stated != crc)
      bad_input(path + ": corrupt PNG (chunk '" + type + "' at byte " + std::to_string(at) +
                " fails its CRC-32 check: the file was damaged after it was written)");
#endif
    if (type == "IEND") return;
    at += size_t(len) + 12;
  }
  bad_input(path + ": corrupt PNG (no IEND chunk: the file is cut short)");
}

}  // namespace

Video read_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad_input(path + ": cannot open");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) bad_input(path + ": read error");
  check_chunks(path, bytes);
  const auto* data = bytes.data();
  const int n = int(std::min<size_t>(bytes.size(), size_t(INT32_MAX)));
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(data, n, &w, &h, &comp)) bad_input(path + ": not a readable PNG (" + stb_reason() + ")");
  const bool sixteen = stbi_is_16_bit_from_memory(data, n);
  const int channels = (comp == 1 || comp == 2) ? 1 : 3;  // alpha is dropped
  check_size_claim(path, double(w) * h * comp * (sixteen ? 2 : 1), double(bytes.size()), true,
                   "PNG header claims " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
  Video v(Shape{1, channels, h, w});
  v.full_scale = sixteen ? 65535.f : 255.f;
  auto copy = [&](auto* px) {
    if (!px) bad_input(path + ": corrupt PNG (" + stb_reason() + ")");
    for (int c = 0; c < channels; ++c)
      for (size_t i = 0; i < v.shape.plane(); ++i) v.data[size_t(c) * v.shape.plane() + i] = float(px[i * size_t(comp) + size_t(c)]);
    stbi_image_free(px);
  };
  if (sixteen)
    copy(stbi_load_16_from_memory(data, n, &w, &h, &comp, 0));
  else
    copy(stbi_load_from_memory(data, n, &w, &h, &comp, 0));
  return v;
}

}  // namespace stinr::io
