#include "io/image_io.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "io/durable_file.hpp"
#include "io/readers.hpp"
#include "io/safe_output.hpp"

namespace stinr {
namespace fs = std::filesystem;
namespace {

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

// Video files ffmpeg reads (io/video_read.cpp); not frames of a folder.
bool is_video_ext(const std::string& ext) {
  return ext == ".mkv" || ext == ".avi" || ext == ".mov" || ext == ".nut" || ext == ".mp4" || ext == ".m4v" || ext == ".webm";
}

bool supported(const std::string& ext) {
  return ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".dng" || ext == ".npy";
}

// Values stinr can compute with: finite, and at most 1e30 in magnitude (float32 ends near 3.4e38;
// the sums, norms and scales of larger values overflow to inf, so a result would not be finite).
constexpr float kMaxInputMagnitude = 1e30f;

void check_finite(const Video& v, const std::string& path) {
  for (size_t i = 0; i < v.data.size(); ++i)
    if (!std::isfinite(v.data[i]) || std::fabs(v.data[i]) > kMaxInputMagnitude) {
      const size_t plane = v.shape.plane(), p = i / plane, r = i % plane;
      char value[32];
      std::snprintf(value, sizeof value, "%g", double(v.data[i]));
      bad_input(path + ": value " + value + " at frame " + std::to_string(p / size_t(v.shape.channels)) +
                ", channel " + std::to_string(p % size_t(v.shape.channels)) + ", pixel (" +
                std::to_string(r / size_t(v.shape.width)) + ", " + std::to_string(r % size_t(v.shape.width)) + ") " +
                (std::isfinite(v.data[i]) ? "is beyond 1e30 in magnitude: stinr computes in float32, where such values overflow; scale the data down"
                                          : "is not finite (or beyond float32's range, about 3.4e38)"));
    }
}

}  // namespace

uint64_t check_input_file(const std::string& path, uint64_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int e = errno;
    struct stat l {};
    if (e == ELOOP) bad_input(path + ": a loop of symbolic links, not a file");
    if (e == ENOENT && ::lstat(path.c_str(), &l) == 0) bad_input(path + ": a symbolic link to nothing (it points to a missing file)");
    if (e == ENOENT) bad_input(path + ": no such file");
    bad_input(path + ": cannot read it (" + std::strerror(e) + ")");
  }
  if (S_ISDIR(st.st_mode)) bad_input(path + ": is a folder, expected a file");
  if (!S_ISREG(st.st_mode))
    bad_input(path + ": is " +
              (S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)" : S_ISSOCK(st.st_mode) ? "a socket" : "a device") +
              ", not a regular file; stinr reads only files");
  if (uint64_t(st.st_size) > max_bytes)
    bad_input(path + ": " + std::to_string(uint64_t(st.st_size)) + " bytes, more than the " + std::to_string(max_bytes) +
              " stinr reads from one file");
  return uint64_t(st.st_size);
}

bool is_video_file(const std::string& path) { return is_video_ext(lower_ext(path)); }

Video read_image(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) bad_input(path + ": is a folder, expected an image file");
  check_input_file(path);
  const std::string ext = lower_ext(path);
  Video v;
  if (ext == ".png") v = io::read_png(path);
  else if (ext == ".tif" || ext == ".tiff" || ext == ".dng") v = io::read_tiff(path);
  else if (ext == ".npy") v = io::read_npy(path);
  else if (is_video_ext(ext)) v = io::read_video_file(path);
  else bad_input(path + ": unsupported file type '" + ext + "' (use .png, .tif/.tiff, .dng, .npy or a lossless video: .mkv .avi .mov .nut .mp4)");
  check_finite(v, path);
  return v;
}

// Natural order of file names: runs of digits compare by their value, so f2 comes before f10
// (a folder of f0 .. f11 is read in the order it was written); names with zero-padded numbers of
// one width keep the order of plain string comparison. Ties (f01, f1) fall back to it.
bool natural_less(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])), db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      size_t is = i, js = j;  // the value: leading zeros aside, more digits is larger
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      if (const int c = a.compare(is, ie - is, b, js, je - js); c != 0) return c < 0;
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  if (i < a.size() || j < b.size()) return i == a.size() && j < b.size();
  return a < b;
}

std::vector<std::string> list_frames(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!supported(lower_ext(e.path().string()))) continue;
    std::error_code fe;
    const bool regular = e.is_regular_file(fe);
    if (fe || (!regular && !e.is_directory(fe))) check_input_file(e.path().string());  // names what it is
    if (regular) files.push_back(e.path().string());
  }
  if (ec) bad_input(dir + ": cannot list folder (" + ec.message() + ")");
  std::sort(files.begin(), files.end(), natural_less);
  // A folder stinr wrote holds frame_*.png beside other pictures (trajectories.png): where
  // frame_ files exist, they are the frames.
  std::vector<std::string> named;
  for (const auto& f : files)
    if (fs::path(f).filename().string().rfind("frame_", 0) == 0) named.push_back(f);
  return named.empty() ? files : named;
}

Video read_frames(const std::string& path) { return read_frames(path, 0, 0, nullptr); }

Video read_frames(const std::string& path, int first, int count, int* total) {
  std::error_code ec;
  if (!fs::exists(path, ec)) bad_input(path + ": no such file or folder");
  auto range = [&](int frames) {  // [first, first + count) of `frames`, checked
    if (total) *total = frames;
    if (count == 0) return;
    if (first < 0 || count < 0 || first + count > frames)
      bad_input(path + ": frames " + std::to_string(first) + "-" + std::to_string(first + count - 1) + " asked for, it holds " +
                std::to_string(frames));
  };
  if (!fs::is_directory(path, ec) && is_video_file(path) && count > 0) {  // a video: only those frames decoded
    check_input_file(path);
    Video v = io::read_video_file(path, first, count, total);
    check_finite(v, path);
    return v;
  }
  if (!fs::is_directory(path, ec)) {  // one file: read whole, then the frames asked for
    Video v = read_image(path);
    range(v.shape.frames);
    if (count == 0) return v;
    Video part = v.frames(first, count);
    part.full_scale = v.full_scale, part.cfa = v.cfa;
    return part;
  }
  auto files = list_frames(path);
  if (files.empty()) bad_input(path + ": folder holds no frames (.png, .tif, .tiff, .dng or .npy)");
  range(int(files.size()));
  if (count > 0) files = std::vector<std::string>(files.begin() + first, files.begin() + first + count);
  Video out;
  for (const auto& f : files) {
    Video v = read_image(f);
    if (v.shape.frames != 1) bad_input(f + ": a frame in a folder must be a single image, got " + std::to_string(v.shape.frames) + " frames");
    if (out.data.empty()) {
      out.shape = v.shape;
      out.shape.frames = 0;
      out.full_scale = v.full_scale;
      out.cfa = v.cfa;
    } else if (v.shape.channels != out.shape.channels || v.shape.height != out.shape.height || v.shape.width != out.shape.width) {
      bad_input(f + ": shape " + v.shape.str() + " differs from the first frame's " + files.front() + " (" +
                Shape{1, out.shape.channels, out.shape.height, out.shape.width}.str() + ")");
    }
    if (v.full_scale != out.full_scale)
      bad_input(f + ": stored with a different bit depth from the first frame " + files.front());
    if (v.cfa != out.cfa)
      bad_input(f + ": its colour filter pattern '" + v.cfa + "' differs from the first frame's '" + out.cfa + "' (" + files.front() + ")");
    out.data.insert(out.data.end(), v.data.begin(), v.data.end());
    out.shape.frames++;
  }
  return out;
}

namespace {
// prefix + the frame number with 3 digits, more when there are over 1000 frames (so names sort).
std::string frame_name(const char* prefix, int f, int frames, const char* ext) {
  const int digits = std::max(3, int(std::to_string(std::max(0, frames - 1)).size()));
  std::string n = std::to_string(f);
  n.insert(0, size_t(digits) - n.size(), '0');
  return prefix + n + ext;
}
}  // namespace

void write_frames(const std::string& dir, const Video& v, int bits, float scale) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) bad_input(dir + ": cannot create folder (" + ec.message() + ")");
  for (int f = 0; f < v.shape.frames; ++f) write_png(dir + "/" + frame_name("frame_", f, v.shape.frames, ".png"), v, f, bits, scale);
}

void write_motion(const std::string& dir, const Video& field) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) bad_input(dir + ": cannot create folder (" + ec.message() + ")");
  for (int f = 0; f < field.shape.frames; ++f)
    write_npy(dir + "/" + frame_name("motion_", f, field.shape.frames, ".npy"), field, f);
}

Video read_motion(const std::string& dir) {
  std::error_code ec;
  std::vector<std::string> files;
  if (fs::is_directory(dir, ec))
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file() && name.rfind("motion_", 0) == 0 && lower_ext(name) == ".npy") files.push_back(e.path().string());
    }
  std::sort(files.begin(), files.end(), natural_less);
  // `reconstruct --save npy` writes the whole field as one motion.npy instead of a file per frame.
  const std::string whole = dir + "/motion.npy";
  if (files.empty() && fs::is_regular_file(whole, ec)) {
    Video v = io::read_npy(whole, true);
    check_finite(v, whole);
    return v;
  }
  Video out;
  for (const auto& f : files) {
    Video v = io::read_npy(f, true);
    check_finite(v, f);
    if (out.data.empty()) {
      out.shape = v.shape;
      out.shape.frames = 0;
    } else if (v.shape.height != out.shape.height || v.shape.width != out.shape.width) {
      bad_input(f + ": motion field of " + std::to_string(v.shape.height) + "x" + std::to_string(v.shape.width) +
                " differs from " + files.front() + "'s");
    }
    out.data.insert(out.data.end(), v.data.begin(), v.data.end());
    out.shape.frames++;
  }
  return out;
}

void write_text(const std::string& path, const std::string& text) {
  check_replaceable_file(path);  // never over a symlink, FIFO or device
  std::string tmp;
  FILE* f = open_temporary(path, tmp);  // exclusive: never through a link at PATH.part-PID
  errno = 0;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  int err = errno;
  if (std::fclose(f) != 0 && !err) err = errno;
  if (err == 0 && !ok) err = EIO;
  if (err != 0) {
    std::remove(tmp.c_str());
    write_failed(path + ": writing failed (" + std::string(std::strerror(err)) + ")");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    write_failed(path + ": cannot move the written file into place");
  }
}

std::string read_text(const std::string& path, size_t max_bytes) {
  const uint64_t size = check_input_file(path, max_bytes);
  std::string text(size_t(size), '\0');
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) bad_input(path + ": cannot open it");
  const size_t n = std::fread(text.data(), 1, text.size(), f);
  std::fclose(f);
  if (n != text.size()) bad_input(path + ": short read");
  return text;
}

void io::check_size_claim(const std::string& path, double claim, double file_bytes, bool compressed,
                          const std::string& what) {
  const double limit = compressed ? 1100.0 * file_bytes + 65536.0 : file_bytes;
  if (claim > limit)
    bad_input(path + ": " + what + " (" + std::to_string(uint64_t(claim)) + " bytes), more than the file's " +
              std::to_string(uint64_t(file_bytes)) + " bytes can hold");
}

Video to_unit(Video v) {
  if (v.full_scale > 0) {
    const float inv = 1.f / v.full_scale;
    for (float& x : v.data) x *= inv;
    v.full_scale = 0;
  }
  return v;
}

}  // namespace stinr
