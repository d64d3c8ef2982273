// TIFF reader on libtiff: 8/16-bit unsigned or 32-bit float, 1/3/4 samples (contiguous or
// planar-separate), strips, one frame per full-resolution page.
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

namespace {

// One page's layout; every page of a stack must have the first's.
struct PageFormat {
  uint32_t w = 0, h = 0;
  uint16_t bits = 0, spp = 1, fmt = SAMPLEFORMAT_UINT;
  bool separate = false;  // planar-separate: one plane of scanlines per sample
  bool operator==(const PageFormat& o) const {
    return w == o.w && h == o.h && bits == o.bits && spp == o.spp && fmt == o.fmt && separate == o.separate;
  }
  std::string str() const {
    return std::to_string(w) + "x" + std::to_string(h) + ", " + std::to_string(spp) + " sample(s) of " + std::to_string(bits) +
           "-bit " + (fmt == SAMPLEFORMAT_IEEEFP ? "float" : fmt == SAMPLEFORMAT_INT ? "signed" : "unsigned");
  }
};

// The current page's layout, checked; `where` names it in messages ("" for a single page).
PageFormat page_format(TIFF* tif, const std::string& where) {
  PageFormat p;
  uint16_t planar = PLANARCONFIG_CONTIG;
  TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &p.w);
  TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &p.h);
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &p.bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &p.spp);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &p.fmt);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
  if (p.w == 0 || p.h == 0 || p.w > (1u << 16) || p.h > (1u << 16))
    bad_input(where + "TIFF size " + std::to_string(p.w) + "x" + std::to_string(p.h) + " out of range");
  const bool ok_depth = (p.fmt == SAMPLEFORMAT_UINT && (p.bits == 8 || p.bits == 16)) || (p.fmt == SAMPLEFORMAT_IEEEFP && p.bits == 32);
  if (!ok_depth)
    bad_input(where + "unsupported TIFF sample format (" + std::to_string(p.bits) + "-bit " +
              (p.fmt == SAMPLEFORMAT_IEEEFP ? "float" : p.fmt == SAMPLEFORMAT_INT ? "signed" : "unsigned") +
              "); stinr reads 8/16-bit unsigned and 32-bit float");
  if (p.spp != 1 && p.spp != 3 && p.spp != 4)
    bad_input(where + "TIFF with " + std::to_string(p.spp) + " samples per pixel not supported (1, 3 or 4)");
  p.separate = planar == PLANARCONFIG_SEPARATE && p.spp > 1;
  if (TIFFIsTiled(tif)) bad_input(where + "tiled TIFF not supported (save as strips)");
  return p;
}

}  // namespace

// Every full-resolution page is a frame (a stack as tifffile, ImageJ and camera software write
// video); reduced-resolution pages (thumbnails, pyramid levels) are skipped.
Video read_tiff(const std::string& path) {
  TIFFSetErrorHandler(on_tiff_error);
  TIFFSetWarningHandler(on_tiff_warning);
  tiff_error.clear();
  if (FILE* f = std::fopen(path.c_str(), "rb")) std::fclose(f);
  else bad_input(path + ": cannot open");
  std::unique_ptr<TIFF, void (*)(TIFF*)> tif(TIFFOpen(path.c_str(), "r"), &TIFFClose);
  if (!tif) bad_input(path + ": not a readable TIFF (" + tiff_error + ")");
  const int pages = TIFFNumberOfDirectories(tif.get());
  if (pages < 1) bad_input(path + ": a TIFF without pages (" + tiff_error + ")");
  std::error_code fec;
  const auto file_bytes = std::filesystem::file_size(path, fec);
  Video v;
  PageFormat first;
  bool have_first = false;
  double claimed = 0;  // every page's samples, against what the file can hold
  for (int page = 0; page < pages; ++page) {
    if (page > 0 && !TIFFReadDirectory(tif.get()))
      bad_input(path + ": corrupt TIFF: page " + std::to_string(page + 1) + " of " + std::to_string(pages) + " cannot be read (" +
                tiff_error + ")");
    uint32_t subfile = 0;
    TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SUBFILETYPE, &subfile);
    if (pages > 1 && (subfile & FILETYPE_REDUCEDIMAGE)) continue;
    const std::string where = path + ": " + (pages > 1 ? "page " + std::to_string(page + 1) + " of " + std::to_string(pages) + ": " : "");
    const PageFormat p = page_format(tif.get(), where);
    if (!have_first) {
      first = p, have_first = true;
      v.shape = Shape{0, p.spp == 1 ? 1 : 3, int(p.h), int(p.w)};
      v.full_scale = p.bits == 8 ? 255.f : p.bits == 16 ? 65535.f : 0.f;
    } else if (!(p == first)) {
      bad_input(where + "is " + p.str() + ", the first page " + first.str() + " (every page of a stack is a frame of one video)");
    }
    uint16_t compression = COMPRESSION_NONE;
    TIFFGetFieldDefaulted(tif.get(), TIFFTAG_COMPRESSION, &compression);
    claimed += double(p.w) * p.h * p.spp * (p.bits / 8);
    if (!fec)
      check_size_claim(path, claimed, double(file_bytes), compression != COMPRESSION_NONE,
                       "TIFF header claims " + (pages > 1 ? "pages of " : std::string()) + std::to_string(p.w) + "x" +
                           std::to_string(p.h) + "x" + std::to_string(p.spp) + " samples" +
                           (pages > 1 ? " up to page " + std::to_string(page + 1) : std::string()));
    const int channels = v.shape.channels;
    std::vector<uint8_t> line(size_t(TIFFScanlineSize(tif.get())));
    const size_t per_line = p.separate ? 1 : p.spp;  // samples a scanline holds per pixel
    if (line.size() < size_t(p.w) * per_line * (p.bits / 8)) bad_input(where + "inconsistent TIFF scanline size");
    const size_t plane = size_t(p.w) * p.h, base = v.data.size();
    v.data.resize(base + plane * size_t(channels));
    // Contiguous: each scanline holds every sample of its pixels; separate: sample c's plane
    // of scanlines (a 4th sample, alpha, is left unread either way).
    for (int pass = 0; pass < (p.separate ? channels : 1); ++pass)
      for (uint32_t y = 0; y < p.h; ++y) {
        if (TIFFReadScanline(tif.get(), line.data(), y, uint16_t(pass)) < 0)
          bad_input(where + "corrupt or truncated TIFF at row " + std::to_string(y) + " (" + tiff_error + ")");
        for (uint32_t x = 0; x < p.w; ++x)
          for (int c = p.separate ? pass : 0; c < (p.separate ? pass + 1 : channels); ++c) {
            const size_t i = size_t(x) * per_line + (p.separate ? 0 : size_t(c));
            float val;
            if (p.bits == 8) val = line[i];
            else if (p.bits == 16) { uint16_t u; std::memcpy(&u, &line[i * 2], 2); val = u; }
            else std::memcpy(&val, &line[i * 4], 4);
            v.data[base + size_t(c) * plane + size_t(y) * p.w + x] = val;
          }
      }
    v.shape.frames++;
  }
  if (!have_first) bad_input(path + ": a TIFF whose " + std::to_string(pages) + " pages are all reduced-resolution images");
  return v;
}

}  // namespace stinr::io
