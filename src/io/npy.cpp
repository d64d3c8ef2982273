// .npy reader (NumPy format versions 1-3, little-endian, C order), as LenslessPiCam writes.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/readers.hpp"

namespace stinr::io {

namespace {

// The header's dictionary: dtype, order and shape, read strictly.
struct NpyHeader {
  std::string descr, dims;  // dims: the shape's text, for messages
  std::vector<long> shape;
  int bytes = 0;            // of an element
};

std::string read_header_text(std::istream& f, const std::string& path) {
  char magic[8];
  if (!f.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0) bad_input(path + ": not a .npy file (bad magic)");
  const int major = uint8_t(magic[6]);
  uint32_t hlen = 0;
  if (major == 1) {
    uint8_t b[2];
    if (!f.read(reinterpret_cast<char*>(b), 2)) bad_input(path + ": truncated .npy header");
    hlen = b[0] | (b[1] << 8);
  } else if (major == 2 || major == 3) {
    uint8_t b[4];
    if (!f.read(reinterpret_cast<char*>(b), 4)) bad_input(path + ": truncated .npy header");
    hlen = b[0] | (b[1] << 8) | (b[2] << 16) | (uint32_t(b[3]) << 24);
  } else {
    bad_input(path + ": unsupported .npy version " + std::to_string(major));
  }
  if (hlen > (1u << 20)) bad_input(path + ": .npy header too long");
  std::string header(hlen, '\0');
  if (!f.read(header.data(), hlen)) bad_input(path + ": truncated .npy header");
  return header;
}

// Calls at(i) for each occurrence of `'key'` followed by blanks, ':' and blanks, with i the index
// of what follows them, until at returns true; returns whether one did. A linear scan:
// std::regex recursed per character and overflowed the stack on headers of tens of kilobytes,
// which the format allows.
template <class At>
bool each_value(const std::string& h, const std::string& key, At at) {
  const std::string k = "'" + key + "'";
  const auto blank = [&](size_t i) { return i < h.size() && std::isspace(static_cast<unsigned char>(h[i])); };
  for (size_t pos = h.find(k); pos != std::string::npos; pos = h.find(k, pos + 1)) {
    size_t i = pos + k.size();
    while (blank(i)) ++i;
    if (i >= h.size() || h[i] != ':') continue;
    ++i;
    while (blank(i)) ++i;
    if (at(i)) return true;
  }
  return false;
}

// The value of `'key'` in the header's dictionary: the first one that opens with `open` and
// closes with `close` (the text between them, none of it `close`), as a regular expression
// `'key'\s*:\s*open([^close]*)close` finds it.
bool dict_value(const std::string& h, const std::string& key, char open, char close, std::string& out) {
  return each_value(h, key, [&](size_t i) {
    if (i >= h.size() || h[i] != open) return false;
    const size_t end = h.find(close, i + 1);
    if (end == std::string::npos) return false;
    out = h.substr(i + 1, end - i - 1);
    return true;
  });
}

// Whether `'key'` is followed by blanks, ':', blanks and `word` anywhere in the header.
bool dict_word(const std::string& h, const std::string& key, const std::string& word) {
  return each_value(h, key, [&](size_t i) { return h.compare(i, word.size(), word) == 0; });
}

NpyHeader parse_header(const std::string& header, const std::string& path) {
  NpyHeader h;
  if (!dict_value(header, "descr", '\'', '\'', h.descr)) bad_input(path + ": .npy header has no 'descr'");
  if (dict_word(header, "fortran_order", "True"))
    bad_input(path + ": Fortran-ordered .npy arrays are not supported (save with C order)");
  std::string dims;
  if (!dict_value(header, "shape", '(', ')', dims)) bad_input(path + ": .npy header has no 'shape'");
  h.dims = dims.size() > 64 ? dims.substr(0, 60) + " ..." : dims;  // messages quote at most this
  // The shape strictly: comma-separated non-negative integers, a trailing comma allowed
  // ("(32, -32)" or "(3x4)" is refused, not read as something else).
  std::vector<std::string> toks(1);
  for (char c : dims) {
    if (c == ',') toks.emplace_back();
    else if (c != ' ') toks.back() += c;
  }
  if (toks.back().empty()) toks.pop_back();  // "(5,)" or "()"
  for (const std::string& t : toks) {
    if (t.empty() || t.size() > 9 || t.find_first_not_of("0123456789") != std::string::npos)
      bad_input(path + ": .npy shape '(" + h.dims + ")' is not a list of non-negative integers");
    h.shape.push_back(std::stol(t));
  }
  if (h.descr == "<f4") h.bytes = 4;
  else if (h.descr == "<f8") h.bytes = 8;
  else if (h.descr == "<u2") h.bytes = 2;
  else if (h.descr == "|u1" || h.descr == "<u1") h.bytes = 1;
  else
    bad_input(path + ": .npy dtype '" + (h.descr.size() > 64 ? h.descr.substr(0, 60) + " ..." : h.descr) +
              "' not supported (float32, float64, uint16, uint8)");
  return h;
}

// The array's shape as frames x channels x H x W: (H,W), (H,W,C), (N,H,W), (N,H,W,C); a motion
// field is (H,W,2).
Shape video_shape(const NpyHeader& h, bool field, const std::string& path) {
  const std::vector<long>& shape = h.shape;
  Shape s;
  if (field) {
    if ((shape.size() != 3 && shape.size() != 4) || shape.back() != 2)
      bad_input(path + ": .npy shape '(" + h.dims + ")' is not a motion field: (H,W,2) or (F,H,W,2) expected (dx, dy per pixel)");
    s = shape.size() == 3 ? Shape{1, 2, int(shape[0]), int(shape[1])} : Shape{int(shape[0]), 2, int(shape[1]), int(shape[2])};
  } else if (shape.size() == 2) s = {1, 1, int(shape[0]), int(shape[1])};
  else if (shape.size() == 3 && (shape[2] == 1 || shape[2] == 3)) s = {1, int(shape[2]), int(shape[0]), int(shape[1])};
  else if (shape.size() == 3) s = {int(shape[0]), 1, int(shape[1]), int(shape[2])};
  else if (shape.size() == 4 && (shape[3] == 1 || shape[3] == 3)) s = {int(shape[0]), int(shape[3]), int(shape[1]), int(shape[2])};
  else bad_input(path + ": .npy shape '(" + h.dims + ")' not supported: (H,W), (H,W,C), (N,H,W) or (N,H,W,C) with C 1 or 3");
  for (long d : shape)
    if (d < 1 || d > (1 << 20)) bad_input(path + ": .npy dimension " + std::to_string(d) + " out of range");
  if (s.count() > (size_t(1) << 32)) bad_input(path + ": .npy array too large");
  return s;
}

// Interleaved (.., H, W, C) elements -> planar (.., C, H, W) floats.
void to_planar(const std::vector<char>& raw, int bytes, Video& v) {
  const Shape& s = v.shape;
  const size_t C = size_t(s.channels), HW = s.plane();
  for (size_t fr = 0; fr < size_t(s.frames); ++fr)
    for (size_t p = 0; p < HW; ++p)
      for (size_t c = 0; c < C; ++c) {
        const size_t src = (fr * HW + p) * C + c;
        float val;
        if (bytes == 4) std::memcpy(&val, &raw[src * 4], 4);
        else if (bytes == 8) { double d; std::memcpy(&d, &raw[src * 8], 8); val = float(d); }
        else if (bytes == 2) { uint16_t u; std::memcpy(&u, &raw[src * 2], 2); val = float(u); }
        else val = float(uint8_t(raw[src]));
        v.data[(fr * C + c) * HW + p] = val;
      }
}

}  // namespace

namespace {
Video read_npy_from(std::istream& f, const std::string& path, bool field) {
  const NpyHeader h = parse_header(read_header_text(f, path), path);
  const Shape s = video_shape(h, field, path);
  // The file must hold the data the header claims before anything that size is allocated.
  const std::streamoff data_at = f.tellg();
  f.seekg(0, std::ios::end);
  const std::streamoff file_bytes = f.tellg();
  f.seekg(data_at);
  const size_t need = s.count() * size_t(h.bytes);
  if (data_at < 0 || file_bytes < data_at || size_t(file_bytes - data_at) < need)
    bad_input(path + ": .npy data truncated: shape (" + h.dims + ") needs " + std::to_string(need) + " bytes, the file holds " +
              std::to_string(std::max<std::streamoff>(0, file_bytes - data_at)));
  std::vector<char> raw(need);
  if (!f.read(raw.data(), std::streamsize(raw.size())))
    bad_input(path + ": .npy data truncated (expected " + std::to_string(raw.size()) + " bytes for shape (" + h.dims + "))");
  Video v(s);
  v.full_scale = h.bytes == 1 ? 255.f : (h.bytes == 2 ? 65535.f : 0.f);
  to_planar(raw, h.bytes, v);
  return v;
}
}  // namespace

Video read_npy(const std::string& path, bool field) {
  std::ifstream f(path, std::ios::binary);
  if (!f) bad_input(path + ": cannot open");
  return read_npy_from(f, path, field);
}

Video read_npy_bytes(const std::string& bytes, const std::string& path, bool field) {
  std::istringstream f(bytes, std::ios::binary);
  return read_npy_from(f, path, field);
}

}  // namespace stinr::io

namespace stinr {

namespace {

// A float32 .npy of the given shape, C order, element i from at(i), through a temporary file.
template <class At>
void write_f32_npy(const std::string& path, const std::vector<size_t>& dims, At at) {
  std::string shape;
  size_t n = 1;
  for (size_t d : dims) shape += (shape.empty() ? "" : ", ") + std::to_string(d), n *= d;
  if (dims.size() == 1) shape += ",";  // (a,) is a tuple, (a) is not
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + shape + "), }";
  // Magic, version 1.0, header length, header padded with spaces to a multiple of 64 bytes.
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out = std::string("\x93NUMPY\x01\x00", 8);
  out += char(header.size() & 0xff), out += char(header.size() >> 8);
  out += header;
  const size_t base = out.size();
  out.resize(base + 4 * n);
  for (size_t i = 0; i < n; ++i) {
    const float val = at(i);
    std::memcpy(&out[base + 4 * i], &val, 4);
  }
  write_text(path, out);
}

}  // namespace

void write_npy(const std::string& path, const Video& v, int frame) {
  const Shape& s = v.shape;
  const size_t C = size_t(s.channels);
  std::vector<size_t> dims = {size_t(s.height), size_t(s.width)};
  if (C > 1) dims.push_back(C);
  write_f32_npy(path, dims, [&](size_t i) { return v.plane(frame, int(i % C))[i / C]; });
}

void write_npy_video(const std::string& path, const Video& v) {
  const Shape& s = v.shape;
  const size_t C = size_t(s.channels), P = s.plane();
  write_f32_npy(path, {size_t(s.frames), size_t(s.height), size_t(s.width), C}, [&](size_t i) {
    const size_t f = i / (P * C), r = i % (P * C);
    return v.plane(int(f), int(r % C))[r / C];
  });
}

}  // namespace stinr
