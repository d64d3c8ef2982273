// PNG writer on libpng (8- and 16-bit; stb_image_write has no 16-bit PNG).
#include <png.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "io/durable_file.hpp"
#include "io/safe_output.hpp"
#include "io/image_io.hpp"

namespace stinr {

void write_png(const std::string& path, const Video& v, int frame, int bits, float scale, const std::string& software) {
  if (bits != 8 && bits != 16) bad_input("write_png: bits must be 8 or 16");
  if (frame < 0 || frame >= v.shape.frames) bad_input("write_png: frame out of range");
  if (v.shape.channels != 1 && v.shape.channels != 3) bad_input("write_png: 1 or 3 channels");
  const int W = v.shape.width, H = v.shape.height, C = v.shape.channels;
  const double maxv = bits == 8 ? 255.0 : 65535.0;
  const size_t bpp = size_t(C) * (bits / 8);
  std::vector<png_byte> rows(size_t(H) * W * bpp);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < C; ++c) {
        double val = double(v.at(frame, c, y, x)) * scale;
        if (!(val > 0)) val = 0;  // also NaN -> 0
        if (val > 1) val = 1;
        const unsigned q = unsigned(std::lround(val * maxv));
        png_byte* p = &rows[(size_t(y) * W + x) * bpp + size_t(c) * (bits / 8)];
        if (bits == 8) p[0] = png_byte(q);
        else { p[0] = png_byte(q >> 8); p[1] = png_byte(q & 0xff); }  // PNG is big-endian
      }
  check_replaceable_file(path);  // never over a symlink, FIFO or device
  std::string tmp;
  FILE* f = open_temporary(path, tmp);  // exclusive: never through a link at PATH.part-PID
  // libpng's errors end in our message below (naming the file and errno), not on stderr.
  png_structp png = png_create_write_struct(
      PNG_LIBPNG_VER_STRING, nullptr, [](png_structp p, png_const_charp) { png_longjmp(p, 1); }, [](png_structp, png_const_charp) {});
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  volatile bool ok = png && info;  // volatile: read after a longjmp from libpng
  if (ok && setjmp(png_jmpbuf(png))) ok = false;
  else if (ok) {
    png_init_io(png, f);
    png_set_IHDR(png, info, png_uint_32(W), png_uint_32(H), bits, C == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_text text{};
    std::string key = "Software", value = software;  // libpng takes non-const pointers
    text.compression = PNG_TEXT_COMPRESSION_NONE;
    text.key = key.data();
    text.text = value.data();
    if (!software.empty()) png_set_text(png, info, &text, 1);
    png_write_info(png, info);
    for (int y = 0; y < H; ++y) png_write_row(png, &rows[size_t(y) * W * bpp]);
    png_write_end(png, nullptr);
  }
  int err = ok ? 0 : errno;
  png_destroy_write_struct(&png, &info);
  const bool closed = std::fclose(f) == 0;
  if (!closed && !err) err = errno;
  std::error_code ec;
  if (!ok || !closed) {
    std::filesystem::remove(tmp, ec);
    write_failed(path + ": writing PNG failed (" + std::string(std::strerror(err ? err : EIO)) + ")");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    write_failed(path + ": cannot move the written PNG into place");
  }
}

}  // namespace stinr
