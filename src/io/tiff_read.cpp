// TIFF reader on libtiff: 8/16-bit unsigned or 32-bit float, 1/3/4 samples, strips.
#include <tiffio.h>

#include <cstdarg>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "core/error.hpp"
#include "io/readers.hpp"

namespace stinr::io {
namespace {

thread_local std::string tiff_error;

void on_tiff_error(const char* module, const char* fmt, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  tiff_error = std::string(module ? module : "libtiff") + ": " + buf;
}
void on_tiff_warning(const char*, const char*, va_list) {}  // unknown tags etc. are harmless

}  // namespace

Video read_tiff(const std::string& path) {
  TIFFSetErrorHandler(on_tiff_error);
  TIFFSetWarningHandler(on_tiff_warning);
  tiff_error.clear();
  if (FILE* f = std::fopen(path.c_str(), "rb")) std::fclose(f);
  else bad_input(path + ": cannot open");
  std::unique_ptr<TIFF, void (*)(TIFF*)> tif(TIFFOpen(path.c_str(), "r"), &TIFFClose);
  if (!tif) bad_input(path + ": not a readable TIFF (" + tiff_error + ")");
  uint32_t w = 0, h = 0;
  uint16_t bits = 0, spp = 1, fmt = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
  TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &h);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SAMPLEFORMAT, &fmt);
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_PLANARCONFIG, &planar);
  if (w == 0 || h == 0 || w > (1u << 16) || h > (1u << 16)) bad_input(path + ": TIFF size " + std::to_string(w) + "x" + std::to_string(h) + " out of range");
  const bool ok_depth = (fmt == SAMPLEFORMAT_UINT && (bits == 8 || bits == 16)) || (fmt == SAMPLEFORMAT_IEEEFP && bits == 32);
  if (!ok_depth)
    bad_input(path + ": unsupported TIFF sample format (" + std::to_string(bits) + "-bit " +
              (fmt == SAMPLEFORMAT_IEEEFP ? "float" : fmt == SAMPLEFORMAT_INT ? "signed" : "unsigned") +
              "); stinr reads 8/16-bit unsigned and 32-bit float");
  if (spp != 1 && spp != 3 && spp != 4) bad_input(path + ": TIFF with " + std::to_string(spp) + " samples per pixel not supported (1, 3 or 4)");
  if (planar != PLANARCONFIG_CONTIG && spp > 1) bad_input(path + ": planar-separate TIFF not supported");
  if (TIFFIsTiled(tif.get())) bad_input(path + ": tiled TIFF not supported (save as strips)");
  const int channels = spp == 1 ? 1 : 3;
  uint16_t compression = COMPRESSION_NONE;
  TIFFGetFieldDefaulted(tif.get(), TIFFTAG_COMPRESSION, &compression);
  std::error_code fec;
  const auto file_bytes = std::filesystem::file_size(path, fec);
  if (!fec)
    check_size_claim(path, double(w) * h * spp * (bits / 8), double(file_bytes), compression != COMPRESSION_NONE,
                     "TIFF header claims " + std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(spp) +
                         " samples");
  Video v(Shape{1, channels, int(h), int(w)});
  v.full_scale = bits == 8 ? 255.f : bits == 16 ? 65535.f : 0.f;
  std::vector<uint8_t> line(size_t(TIFFScanlineSize(tif.get())));
  if (line.size() < size_t(w) * spp * (bits / 8)) bad_input(path + ": inconsistent TIFF scanline size");
  for (uint32_t y = 0; y < h; ++y) {
    if (TIFFReadScanline(tif.get(), line.data(), y, 0) < 0)
      bad_input(path + ": corrupt or truncated TIFF at row " + std::to_string(y) + " (" + tiff_error + ")");
    for (uint32_t x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        const size_t i = size_t(x) * spp + size_t(c);
        float val;
        if (bits == 8) val = line[i];
        else if (bits == 16) { uint16_t u; std::memcpy(&u, &line[i * 2], 2); val = u; }
        else std::memcpy(&val, &line[i * 4], 4);
        v.at(0, c, int(y), int(x)) = val;
      }
  }
  return v;
}

}  // namespace stinr::io
