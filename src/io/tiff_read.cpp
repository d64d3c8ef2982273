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

namespace {

// An unsigned integer tag's values, in whatever form libtiff keeps the tag (a counted or fixed
// array, or one value; bytes, shorts or longs), so a file's SHORT where the DNG spec allows LONG
// reads the same. Empty when the tag is absent or not integer.
std::vector<uint32_t> tag_values(TIFF* tif, uint32_t tag) {
  const TIFFField* f = TIFFFieldWithTag(tif, tag);
  if (!f) return {};
  const int size = TIFFFieldSetGetSize(f), count_size = TIFFFieldSetGetCountSize(f);
  if (size != 1 && size != 2 && size != 4) return {};
  auto at = [&](const void* p, size_t i) -> uint32_t {
    if (size == 1) return static_cast<const uint8_t*>(p)[i];
    if (size == 2) return static_cast<const uint16_t*>(p)[i];
    return static_cast<const uint32_t*>(p)[i];
  };
  std::vector<uint32_t> out;
  void* data = nullptr;
  if (count_size == 2 || count_size == 4) {
    uint16_t n16 = 0;
    uint32_t n32 = 0;
    const int ok = count_size == 2 ? TIFFGetField(tif, tag, &n16, &data) : TIFFGetField(tif, tag, &n32, &data);
    const uint32_t n = count_size == 2 ? n16 : n32;
    if (!ok || !data) return {};
    for (uint32_t i = 0; i < n && i < 64; ++i) out.push_back(at(data, i));
  } else if (TIFFFieldReadCount(f) > 1) {  // a fixed array, by pointer
    if (!TIFFGetField(tif, tag, &data) || !data) return {};
    for (int i = 0; i < TIFFFieldReadCount(f); ++i) out.push_back(at(data, size_t(i)));
  } else {  // one value, by value
    uint32_t v32 = 0;
    uint16_t v16 = 0;
    uint8_t v8 = 0;
    const int ok = size == 4 ? TIFFGetField(tif, tag, &v32) : size == 2 ? TIFFGetField(tif, tag, &v16) : TIFFGetField(tif, tag, &v8);
    if (!ok) return {};
    out.push_back(size == 4 ? v32 : size == 2 ? v16 : v8);
  }
  return out;
}

// A CFA page's 2x2 pattern from the top-left pixel (DNG's CFARepeatPatternDim and CFAPattern:
// 0 red, 1 green, 2 blue), "" when absent or not a Bayer 2x2.
std::string cfa_pattern(TIFF* tif) {
  uint16_t photometric = 0;
  if (!TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &photometric) || photometric != PHOTOMETRIC_CFA) return "";
  const std::vector<uint32_t> dim = tag_values(tif, TIFFTAG_CFAREPEATPATTERNDIM), pat = tag_values(tif, TIFFTAG_CFAPATTERN);
  if (dim.size() != 2 || dim[0] != 2 || dim[1] != 2 || pat.size() != 4) return "";
  std::string out;
  for (uint32_t k : pat) {
    if (k > 2) return "";
    out += "rgb"[k];
  }
  return out == "rggb" || out == "bggr" || out == "grbg" || out == "gbrg" ? out : "";
}

// Reading a file's frames: every page that is one, checked against the first.
struct TiffFrames {
  TIFF* tif;
  const std::string& path;
  double file_bytes = -1;
  Video v;
  PageFormat first;
  bool have_first = false;
  double claimed = 0;  // every page's samples, against what the file can hold

  void read_current(const std::string& where, const std::string& count_note) {
    const PageFormat p = page_format(tif, where);
    const std::string cfa = cfa_pattern(tif);
    if (!have_first) {
      first = p, have_first = true;
      v.shape = Shape{0, p.spp == 1 ? 1 : 3, int(p.h), int(p.w)};
      v.full_scale = p.bits == 8 ? 255.f : p.bits == 16 ? 65535.f : 0.f;
      v.cfa = cfa;
      // DNG's WhiteLevel (its first value): a 12-bit sensor's 4095 in 16-bit samples.
      const std::vector<uint32_t> white = cfa.empty() || p.bits != 16 ? std::vector<uint32_t>() : tag_values(tif, TIFFTAG_WHITELEVEL);
      if (!white.empty() && white[0] > 0 && white[0] < 65535) v.full_scale = float(white[0]);
    } else if (!(p == first) || cfa != v.cfa) {
      bad_input(where + "is " + p.str() + (cfa.empty() ? "" : " (CFA " + cfa + ")") + ", the first page " + first.str() +
                (v.cfa.empty() ? "" : " (CFA " + v.cfa + ")") + " (every page of a stack is a frame of one video)");
    }
    uint16_t compression = COMPRESSION_NONE;
    TIFFGetFieldDefaulted(tif, TIFFTAG_COMPRESSION, &compression);
    claimed += double(p.w) * p.h * p.spp * (p.bits / 8);
    if (file_bytes >= 0)
      check_size_claim(path, claimed, file_bytes, compression != COMPRESSION_NONE,
                       "TIFF header claims " + count_note + std::to_string(p.w) + "x" + std::to_string(p.h) + "x" +
                           std::to_string(p.spp) + " samples");
    const int channels = v.shape.channels;
    std::vector<uint8_t> line(size_t(TIFFScanlineSize(tif)));
    const size_t per_line = p.separate ? 1 : p.spp;  // samples a scanline holds per pixel
    if (line.size() < size_t(p.w) * per_line * (p.bits / 8)) bad_input(where + "inconsistent TIFF scanline size");
    const size_t plane = size_t(p.w) * p.h, base = v.data.size();
    v.data.resize(base + plane * size_t(channels));
    // Contiguous: each scanline holds every sample of its pixels; separate: sample c's plane
    // of scanlines (a 4th sample, alpha, is left unread either way).
    for (int pass = 0; pass < (p.separate ? channels : 1); ++pass)
      for (uint32_t y = 0; y < p.h; ++y) {
        if (TIFFReadScanline(tif, line.data(), y, uint16_t(pass)) < 0)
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

  // A reduced page (a DNG's thumbnail) with SubIFDs: its full-resolution sub-images are the
  // frames (libcamera writes the raw mosaic there). False when it has none.
  bool read_sub_images(int page, const std::string& where) {
    uint16_t n = 0;
    uint64_t* offsets = nullptr;
    if (!TIFFGetField(tif, TIFFTAG_SUBIFD, &n, &offsets) || n == 0 || !offsets) return false;
    const std::vector<uint64_t> subs(offsets, offsets + n);  // the field's memory is the directory's
    bool any = false;
    for (size_t k = 0; k < subs.size(); ++k) {
      if (!TIFFSetSubDirectory(tif, subs[k]))
        bad_input(where + "sub-image " + std::to_string(k + 1) + " cannot be read (" + tiff_error + ")");
      uint32_t subfile = 0;
      TIFFGetFieldDefaulted(tif, TIFFTAG_SUBFILETYPE, &subfile);
      if (subfile & FILETYPE_REDUCEDIMAGE) continue;
      read_current(where + "sub-image " + std::to_string(k + 1) + ": ", "");
      any = true;
    }
    if (!TIFFSetDirectory(tif, uint16_t(page))) bad_input(where + "cannot return to the page after its sub-images (" + tiff_error + ")");
    return any;
  }
};

}  // namespace

// Every full-resolution page is a frame (a stack as tifffile, ImageJ and camera software write
// video); reduced-resolution pages (thumbnails, pyramid levels) are skipped, except that a DNG's
// thumbnail leads to its raw image in a SubIFD.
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
  TiffFrames r{tif.get(), path, fec ? -1.0 : double(file_bytes)};
  for (int page = 0; page < pages; ++page) {
    if (page > 0 && !TIFFReadDirectory(tif.get()))
      bad_input(path + ": corrupt TIFF: page " + std::to_string(page + 1) + " of " + std::to_string(pages) + " cannot be read (" +
                tiff_error + ")");
    const std::string where = path + ": " + (pages > 1 ? "page " + std::to_string(page + 1) + " of " + std::to_string(pages) + ": " : "");
    uint32_t subfile = 0;
    TIFFGetFieldDefaulted(tif.get(), TIFFTAG_SUBFILETYPE, &subfile);
    if (subfile & FILETYPE_REDUCEDIMAGE) {
      if (r.read_sub_images(page, where) || pages > 1) continue;
    }
    r.read_current(where, pages > 1 ? "pages of " : "");
  }
  if (!r.have_first) bad_input(path + ": a TIFF whose " + std::to_string(pages) + " pages are all reduced-resolution images");
  return std::move(r.v);
}

}  // namespace stinr::io
