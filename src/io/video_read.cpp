// Video files of raw frames through ffmpeg (io/readers.hpp): ffprobe names the codec and the
// pixel format; only lossless codecs are read, and each pixel format is decoded to a layout that
// keeps the stored values (a 12-bit grey video gives 0..4095, not a rescaled 16-bit range).
// The path goes to ffmpeg as file:PATH, so no name is read as a protocol (http:, pipe:, concat:).
#include <sys/resource.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>
#include <set>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "io/readers.hpp"
#include "io/subprocess.hpp"

namespace stinr::io {
namespace {

// Codecs that only code losslessly. H.264/HEVC/VP9 can be lossless too, but nothing in the
// file says whether they were, so they are refused with the others.
const std::set<std::string>& lossless_codecs() {
  static const std::set<std::string> s = {"ffv1", "ffvhuff", "huffyuv", "utvideo", "magicyuv", "rawvideo", "png", "apng",
                                          "qtrle", "lagarith", "zmbv", "tiff", "zlib", "r210"};
  return s;
}

// How a pixel format is read: what ffmpeg writes it as, its channels and bytes per sample,
// planar order (gbrp: planes G, B, R), and its full scale.
struct RawLayout {
  std::string pix_fmt;
  int channels = 1, bytes = 1;
  bool gbr_planes = false;
  float full_scale = 255;
};

std::optional<RawLayout> layout_of(const std::string& f) {
  auto starts = [&](const char* p) { return f.rfind(p, 0) == 0; };
  auto ends = [&](const char* p) { return f.size() >= std::strlen(p) && f.compare(f.size() - std::strlen(p), std::string::npos, p) == 0; };
  if (f == "gray" || f == "gray8") return RawLayout{"gray", 1, 1, false, 255};
  for (int bits : {9, 10, 12, 14, 16})
    if (f == "gray" + std::to_string(bits) + "le" || f == "gray" + std::to_string(bits) + "be")
      return RawLayout{"gray" + std::to_string(bits) + "le", 1, 2, false, float((1 << bits) - 1)};
  if (starts("bayer_")) {  // a mosaic, kept as one channel for --bayer
    const std::string base = f.substr(0, 10);  // bayer_rggb
    if (ends("8")) return RawLayout{f, 1, 1, false, 255};
    if (ends("16le") || ends("16be")) return RawLayout{base + "16le", 1, 2, false, 65535};
  }
  for (const char* p : {"rgb24", "bgr24", "rgba", "bgra", "argb", "abgr", "rgb0", "bgr0", "0rgb", "0bgr", "gbrp", "gbrap", "pal8"})
    if (f == p) return RawLayout{"rgb24", 3, 1, false, 255};
  for (const char* p : {"rgb48", "bgr48", "rgba64", "bgra64", "gbrp16", "gbrap16"})
    if (f == std::string(p) + "le" || f == std::string(p) + "be") return RawLayout{"rgb48le", 3, 2, false, 65535};
  for (int bits : {9, 10, 12, 14})
    if (f == "gbrp" + std::to_string(bits) + "le" || f == "gbrp" + std::to_string(bits) + "be")
      return RawLayout{"gbrp" + std::to_string(bits) + "le", 3, 2, true, float((1 << bits) - 1)};
  return std::nullopt;
}

// ffprobe's "key=value" lines as a map.
std::map<std::string, std::string> fields(const std::string& text) {
  std::map<std::string, std::string> out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);)
    if (const size_t eq = line.find('='); eq != std::string::npos) out[line.substr(0, eq)] = line.substr(eq + 1);
  return out;
}

// ffmpeg's first line of errors, without its "[matroska,webm @ 0x55c8...] " prefix (an address
// that means nothing to a user).
std::string first_line(const std::string& s) {
  std::string l = s.substr(0, s.find('\n'));
  if (l.size() > 2 && l[0] == '[')
    if (const size_t end = l.find("] "); end != std::string::npos && l.find(" @ 0x") < end) l = l.substr(end + 2);
  if (l.empty()) l = "no reason given";
  return l.size() > 300 ? l.substr(0, 300) + "..." : l;
}

// Where ffmpeg or ffprobe failed under an address-space limit (ulimit -v, which they inherit),
// that may be why: said beside their own reason.
std::string limit_hint() {
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) != 0 || as.rlim_cur == RLIM_INFINITY) return "";
  return " (ffmpeg and ffprobe run under this process's address-space limit, ulimit -v " +
         std::to_string(uint64_t(as.rlim_cur) >> 20) + " MiB, which may be too small for them)";
}

struct Probe {
  std::string codec, pix_fmt;
  int width = 0, height = 0;
  long frames = -1;  // the video stream's packets (one frame each in every codec read): -1 unknown
};

// The stream's codec, pixel format, size and frame count, from the container alone (ffprobe
// counts packets without decoding any), so what decoding needs is known before it starts.
Probe probe(const std::string& path) {
  const std::string ffprobe = find_program("ffprobe");
  if (ffprobe.empty()) bad_input(path + ": reading a video file needs ffprobe and ffmpeg, not on PATH (Debian: apt-get install ffmpeg)");
  const ProgramOutput r = run_program({ffprobe, "-v", "error", "-count_packets", "-select_streams", "v:0", "-show_entries",
                                       "stream=codec_name,pix_fmt,width,height,nb_read_packets", "-of",
                                       "default=noprint_wrappers=1", "file:" + path},
                                      1 << 16);
  if (r.exit_code != 0)
    bad_input(path + ": ffprobe cannot read it (damaged, cut short, or not a video): " + first_line(r.err) + limit_hint());
  std::map<std::string, std::string> f = fields(r.out);
  Probe p;
  p.codec = f["codec_name"], p.pix_fmt = f["pix_fmt"];
  p.width = std::atoi(f["width"].c_str()), p.height = std::atoi(f["height"].c_str());
  if (const std::string& n = f["nb_read_packets"]; !n.empty() && n.find_first_not_of("0123456789") == std::string::npos && n.size() < 12)
    p.frames = std::atol(n.c_str());
  if (p.codec.empty()) bad_input(path + ": holds no video stream");
  return p;
}

// Codecs whose every packet is an image with its own size (a PNG, a TIFF): a frame of another
// size can sit among the others, which the stream's size does not say.
bool sized_per_frame(const std::string& codec) { return codec == "png" || codec == "apng" || codec == "tiff"; }

// Every frame up to first + count (count 0: all) of the stream's size, from ffprobe's decode of
// them: BadInput naming the first frame of another size (ffmpeg would rescale it, or with
// -autoscale 0 give its pixels in another shape).
void check_frame_sizes(const std::string& path, const Probe& p, int first, int count) {
  std::vector<std::string> argv = {find_program("ffprobe"), "-v", "error", "-select_streams", "v:0"};
  if (count > 0) argv.insert(argv.end(), {"-read_intervals", "%+#" + std::to_string(long(first) + count)});
  argv.insert(argv.end(), {"-show_entries", "frame=width,height", "-of", "default=noprint_wrappers=1", "file:" + path});
  const ProgramOutput r = run_program(argv, size_t(1) << 28);
  if (r.exit_code != 0 || r.out_too_large) bad_input(path + ": ffprobe cannot list its frames: " + first_line(r.err) + limit_hint());
  std::stringstream ss(r.out);
  int k = 0, w = -1;
  for (std::string line; std::getline(ss, line);) {
    if (line.rfind("width=", 0) == 0) w = std::atoi(line.c_str() + 6);
    if (line.rfind("height=", 0) != 0) continue;
    const int h = std::atoi(line.c_str() + 7);
    if (w != p.width || h != p.height)
      bad_input(path + ": frame " + std::to_string(k) + " is " + std::to_string(h) + "x" + std::to_string(w) + ", not " +
                std::to_string(p.height) + "x" + std::to_string(p.width) +
                " as its first: a video's frames must all be one size (give them as a folder to see which)");
    ++k, w = -1;
  }
}

std::string gib(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f GiB", bytes / double(1u << 30));
  return b;
}

}  // namespace

Video read_video_file(const std::string& path) { return read_video_file(path, 0, 0, nullptr); }

Video read_video_file(const std::string& path, int first, int count, int* total) {
  const Probe p = probe(path);
  if (p.frames == 0) bad_input(path + ": holds no frames (its video stream is empty)");
  if (!lossless_codecs().count(p.codec))
    bad_input(path + ": its video codec '" + p.codec +
              "' is lossy (or may be: nothing in the file says it was not), so its frames are not the sensor's values and "
              "its compression artefacts are not the noise the reconstruction models. Record with a lossless codec "
              "(ffv1, huffyuv, utvideo, png, rawvideo) or as PNG/TIFF frames");
  const std::optional<RawLayout> l = layout_of(p.pix_fmt);
  if (!l)
    bad_input(path + ": pixel format '" + p.pix_fmt +
              "' is not read: grey (8-16 bit), RGB (8 or 16 bit, planar or packed) and Bayer mosaics are; YUV is a colour "
              "transform of the sensor's values (and usually subsampled)");
  if (p.width < 1 || p.height < 1 || p.width > (1 << 16) || p.height > (1 << 16))
    bad_input(path + ": frame size " + std::to_string(p.height) + "x" + std::to_string(p.width) + " out of range");
  if (total) *total = int(std::min<long>(p.frames, 1 << 30));
  if (count > 0 && p.frames > 0 && (first < 0 || long(first) + count > p.frames))
    bad_input(path + ": frames " + std::to_string(first) + "-" + std::to_string(first + count - 1) + " asked for, it holds " +
              std::to_string(p.frames));
  const size_t frame_bytes = size_t(p.width) * p.height * l->channels * l->bytes;
  // What decoding will hold, known before it starts, against 4 GiB of decoded frames and the
  // memory there is.
  const double wanted = count > 0 ? double(count) : double(std::max(1L, p.frames));
  // Measured: `plan` on 200,000 8-bit frames of 24x32 peaked at 2.41 GB for 154 MB decoded (the
  // frames as float32, the saturation mask, the prepared copies, the plan's statistics: about 15
  // bytes a sample): counted as 20 bytes a sample beside the decoded bytes.
  const double samples = wanted * double(p.width) * p.height * l->channels;
  const double raw = wanted * double(frame_bytes), peak = raw + 20.0 * samples;
  const size_t max_bytes = size_t(1) << 32;  // 4 GiB of decoded frames
  const std::string what = std::to_string(long(wanted)) + " frame(s) of " + std::to_string(p.height) + "x" +
                           std::to_string(p.width) + "x" + std::to_string(l->channels) + " (" + p.pix_fmt + ")";
  if (raw > double(max_bytes))
    bad_input(path + ": " + what + " decode to " + gib(raw) +
              ", more than the 4 GiB stinr decodes from one video: give fewer frames (ffmpeg -frames:v N) or a folder of frames");
  if (const uint64_t avail = available_host_memory_bytes(); avail > 0 && peak > double(avail))
    bad_input(path + ": " + what + " need about " + gib(peak) + " of memory to read (decoded and as floats), and " +
              gib(double(avail)) + " is free: give fewer frames (ffmpeg -frames:v N, or --shard with --summary) or free memory");
  if (sized_per_frame(p.codec)) check_frame_sizes(path, p, first, count);
  std::vector<std::string> argv = {find_program("ffmpeg"), "-nostdin", "-v", "error", "-i", "file:" + path, "-map", "0:v:0",
                                   "-fps_mode", "passthrough", "-autoscale", "0"};  // a frame of another size stays it
  if (count > 0) {  // only the frames asked for are kept
    if (first > 0) argv.insert(argv.end(), {"-vf", "select=gte(n\\," + std::to_string(first) + ")"});
    argv.insert(argv.end(), {"-frames:v", std::to_string(count)});
  }
  argv.insert(argv.end(), {"-f", "rawvideo", "-pix_fmt", l->pix_fmt, "-"});
  const size_t expect = p.frames > 0 ? size_t(wanted) * frame_bytes : 0;
  const ProgramOutput r = run_program(argv, count > 0 ? std::min(max_bytes, size_t(count) * frame_bytes) : max_bytes, expect);
  if (r.out_too_large && count > 0)
    bad_input(path + ": frames " + std::to_string(first) + "-" + std::to_string(first + count - 1) + " decode to more bytes than " +
              std::to_string(count) + " frame(s) of " + std::to_string(p.height) + "x" + std::to_string(p.width) +
              " hold: a frame of another size");
  if (r.out_too_large)
    bad_input(path + ": decodes to more than 4 GiB, more than its container lists (" + what +
              "): give fewer frames (ffmpeg -frames:v N) or a folder of frames");
  if (r.exit_code != 0) bad_input(path + ": ffmpeg cannot decode it: " + first_line(r.err) + limit_hint());
  if (r.out.empty() || r.out.size() % frame_bytes != 0)
    bad_input(path + ": decoding gave " + std::to_string(r.out.size()) + " bytes, not whole frames of " + std::to_string(frame_bytes));
  // As many frames as the container lists, every one of the first's size: ffmpeg skips a frame
  // it cannot decode, and (without rescaling) a frame of another size gives other byte counts.
  if (count > 0 && r.out.size() != size_t(count) * frame_bytes)
    bad_input(path + ": decoding gave the bytes of " + std::to_string(r.out.size() / frame_bytes) + " frame(s) of " +
              std::to_string(p.height) + "x" + std::to_string(p.width) + " from frame " + std::to_string(first) + ", not the " +
              std::to_string(count) + " asked for: a damaged frame (skipped by ffmpeg) or a frame of another size");
  if (count == 0 && p.frames > 0 && r.out.size() != size_t(p.frames) * frame_bytes)
    bad_input(path + ": decoding gave the bytes of " + std::to_string(r.out.size() / frame_bytes) + " frame(s) of " +
              std::to_string(p.height) + "x" + std::to_string(p.width) + ", where its container lists " + std::to_string(p.frames) +
              ": a damaged frame (skipped by ffmpeg) or a frame of another size");
  if (total && p.frames < 0 && count == 0) *total = int(r.out.size() / frame_bytes);
  const int F = int(r.out.size() / frame_bytes), C = l->channels;
  Video v(Shape{F, C, p.height, p.width});
  v.full_scale = l->full_scale;
  const size_t HW = size_t(p.width) * p.height;
  auto sample = [&](size_t i) {
    if (l->bytes == 1) return float(uint8_t(r.out[i]));
    uint16_t u;
    std::memcpy(&u, &r.out[2 * i], 2);  // little-endian, as asked of ffmpeg (and as this machine is)
    return float(u);
  };
  static const int gbr_to_rgb[3] = {1, 2, 0};  // plane k of G, B, R is channel gbr_to_rgb[k]
  for (int f = 0; f < F; ++f)
    for (int c = 0; c < C; ++c)
      for (size_t px = 0; px < HW; ++px) {
        const size_t base = size_t(f) * HW * C;
        const size_t i = l->gbr_planes ? base + size_t(c) * HW + px : base + px * C + c;
        const int dst = l->gbr_planes ? gbr_to_rgb[c] : c;
        v.plane(f, dst)[px] = sample(i);
      }
  for (float x : v.data)
    if (x > l->full_scale) bad_input(path + ": a value " + std::to_string(int(x)) + " above its format's full scale " + std::to_string(int(l->full_scale)));
  return v;
}

}  // namespace stinr::io
