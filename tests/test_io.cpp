// Loaders, writers and preprocessing: every format round trip, every bad input rejected with
// a message naming the file, nothing half-written.
#include <tiffio.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "core/error.hpp"
#include "core/display.hpp"
#include "core/json.hpp"
#include "core/preprocess.hpp"
#include "helpers.hpp"
#include "io/dataset.hpp"
#include "io/durable_file.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "io/plot.hpp"
#include "io/subprocess.hpp"

using namespace stinr;
namespace fs = std::filesystem;

namespace {

template <class T>
void write_tiff(const std::string& path, int h, int w, int spp, int fmt, const std::vector<T>& px) {
  TIFF* t = TIFFOpen(path.c_str(), "w");
  REQUIRE(t);
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, w);
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, h);
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, spp);
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, int(sizeof(T) * 8));
  TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, fmt);
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, spp == 1 ? PHOTOMETRIC_MINISBLACK : PHOTOMETRIC_RGB);
  TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 4);
  for (int y = 0; y < h; ++y) TIFFWriteScanline(t, const_cast<T*>(&px[size_t(y) * w * spp]), uint32_t(y), 0);
  TIFFClose(t);
}

// A stack: one page per entry of `sizes` (h, w), 16-bit grey, page k's pixel i = 1000 k + i;
// `reduced` marks a page as a reduced-resolution image (a thumbnail).
void write_tiff_stack(const std::string& path, const std::vector<std::array<int, 2>>& sizes, int reduced = -1) {
  TIFF* t = TIFFOpen(path.c_str(), "w");
  REQUIRE(t);
  for (size_t k = 0; k < sizes.size(); ++k) {
    const int h = sizes[k][0], w = sizes[k][1];
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, w);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, h);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 16);
    TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, 2);
    if (int(k) == reduced) TIFFSetField(t, TIFFTAG_SUBFILETYPE, FILETYPE_REDUCEDIMAGE);
    std::vector<uint16_t> row(static_cast<size_t>(w));
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) row[size_t(x)] = uint16_t(1000 * k + size_t(y) * w + x);
      TIFFWriteScanline(t, row.data(), uint32_t(y), 0);
    }
    TIFFWriteDirectory(t);
  }
  TIFFClose(t);
}

void write_npy(const std::string& path, const std::string& descr, const std::string& shape, const void* data, size_t bytes) {
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  while ((10 + header.size() + 1) % 64) header += ' ';
  header += '\n';
  std::ofstream f(path, std::ios::binary);
  f.write("\x93NUMPY\x01\x00", 8);
  const uint16_t n = uint16_t(header.size());
  f.put(char(n & 0xff)).put(char(n >> 8));
  f << header;
  f.write(static_cast<const char*>(data), std::streamsize(bytes));
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::BadInput);
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("PNG 8 and 16 bit, grey and RGB, round trip") {
  const std::string d = test::tmp_dir("png");
  Video v(Shape{1, 3, 5, 7});
  for (size_t i = 0; i < v.data.size(); ++i) v.data[i] = float(i % 11) / 10.f;
  write_png(d + "/rgb16.png", v, 0, 16, 1.f);
  write_png(d + "/rgb8.png", v, 0, 8, 1.f);
  const Video a = read_image(d + "/rgb16.png"), b = read_image(d + "/rgb8.png");
  REQUIRE(a.shape == v.shape);
  REQUIRE(b.shape == v.shape);
  for (size_t i = 0; i < v.data.size(); ++i) {
    CHECK(std::fabs(a.data[i] - double(v.data[i]) * 65535.0) <= 0.5001);  // rounded to nearest
    CHECK(std::fabs(b.data[i] - double(v.data[i]) * 255.0) <= 0.5001);
  }
  Video g(Shape{1, 1, 3, 2});
  g.data = {0.f, 0.5f, 1.f, 2.f, -1.f, std::nanf("")};  // clamps, and NaN is written as 0
  write_png(d + "/grey.png", g, 0, 16, 1.f);
  const Video r = read_image(d + "/grey.png");
  CHECK(r.shape == g.shape);
  CHECK(r.data == std::vector<float>{0.f, 32768.f, 65535.f, 65535.f, 0.f, 0.f});
  for (const auto& e : fs::directory_iterator(d))  // no temporary (grey.png.part-PID) left
    CHECK(e.path().filename().string().find(".part") == std::string::npos);
}

TEST_CASE("The probe of an output's folder never removes an entry of its name") {
  const std::string d = test::tmp_dir("probe");
  const std::string probe = d + "/.stinr-probe-" + std::to_string(getpid());
  fs::create_directory(probe);  // a folder (empty) of the probe's name: kept, the folder still writable
  CHECK(plan_output_file("--metrics-json", d + "/m.json", {}, "stinr reconstruct", false, "--force") == d + "/m.json");
  CHECK(fs::is_directory(probe));
  fs::remove(probe);
  fs::create_symlink(d + "/nowhere", probe);  // a dangling link: kept as it is
  CHECK(plan_output_file("--metrics-json", d + "/m.json", {}, "stinr reconstruct", false, "--force") == d + "/m.json");
  CHECK(fs::is_symlink(probe));
}

namespace {
std::string frame_name(int i) {  // f0.png .. f11.png, unpadded
  std::string n = "f";
  n += std::to_string(i);
  n += ".png";
  return n;
}
}  // namespace

TEST_CASE("A folder of frames is read in natural order: f2 before f10, zero-padded names as before") {
  const std::string d = test::tmp_dir("natural");
  for (int i = 0; i < 12; ++i) {
    Video v(Shape{1, 1, 2, 2});
    v.data.assign(4, float(i) / 11.f);
    write_png(d + "/" + frame_name(i), v, 0, 16, 1.f);
  }
  const std::vector<std::string> files = list_frames(d);
  REQUIRE(files.size() == 12);
  for (int i = 0; i < 12; ++i) CHECK(fs::path(files[size_t(i)]).filename().string() == frame_name(i));
  const std::vector<std::string> padded = {"frame_000.png", "frame_001.png", "frame_010.png", "frame_100.png"};
  for (size_t i = 0; i + 1 < padded.size(); ++i) CHECK(natural_less(padded[i], padded[i + 1]));
  CHECK(natural_less("a9b", "a10b"));
  CHECK_FALSE(natural_less("a10b", "a9b"));
  CHECK(natural_less("f01", "f1"));  // equal values: as strings
  CHECK(natural_less("f1", "f1a"));
  CHECK_FALSE(natural_less("f1", "f1"));
}

TEST_CASE("Writers create their temporary exclusively: never through a link at its name, never over a user's PATH.part") {
  const std::string d = test::tmp_dir("temporaries");
  const std::string pid = std::to_string(getpid());
  std::ofstream(d + "/victim") << "the user's";
  std::ofstream(d + "/m.json.part") << "mine";  // the name the writers once used: a user's file now
  write_text(d + "/m.json", "new");
  CHECK(read_text(d + "/m.json", 100) == "new");
  CHECK(read_text(d + "/m.json.part", 100) == "mine");
  Video g(Shape{1, 1, 2, 2});
  g.data = {0.f, 0.25f, 0.5f, 1.f};
  const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> writers = {
      {"write_text", [](const std::string& p) { write_text(p, "x"); }},
      {"write_file_durably", [](const std::string& p) { write_file_durably(p, "x"); }},
      {"write_png", [&](const std::string& p) { write_png(p, g, 0, 16, 1.f); }},
  };
  for (const auto& [name, write] : writers) {
    CAPTURE(name);
    const std::string out = d + "/" + name + ".out";
    fs::create_symlink(d + "/victim", out + ".part-" + pid);  // this process's temporary name
    const std::string why = ".part-" + pid + ", the name of its temporary, is already there";
    CHECK_THROWS_WITH_AS(write(out), doctest::Contains(why.c_str()), Error);
    CHECK(fs::is_symlink(out + ".part-" + pid));
    CHECK(read_text(d + "/victim", 100) == "the user's");
    CHECK_FALSE(fs::exists(out));
    fs::remove(out + ".part-" + pid);
    write(out);  // and once the name is free, the write goes ahead
    CHECK(fs::exists(out));
    CHECK_FALSE(fs::exists(fs::symlink_status(out + ".part-" + pid)));
  }
}

TEST_CASE("TIFF 8/16-bit and float32, grey and RGB") {
  const std::string d = test::tmp_dir("tiff");
  std::vector<uint16_t> u16(6 * 4);
  for (size_t i = 0; i < u16.size(); ++i) u16[i] = uint16_t(i * 1000);
  write_tiff(d + "/u16.tif", 4, 6, 1, SAMPLEFORMAT_UINT, u16);
  Video v = read_image(d + "/u16.tif");
  REQUIRE(v.shape == Shape{1, 1, 4, 6});
  CHECK(v.at(0, 0, 3, 5) == 23000.f);
  std::vector<float> f32(3 * 2 * 3);
  for (size_t i = 0; i < f32.size(); ++i) f32[i] = 0.25f * float(i);
  write_tiff(d + "/rgb.tif", 2, 3, 3, SAMPLEFORMAT_IEEEFP, f32);
  v = read_image(d + "/rgb.tif");
  REQUIRE(v.shape == Shape{1, 3, 2, 3});
  CHECK(v.at(0, 1, 1, 2) == 0.25f * float((1 * 3 + 2) * 3 + 1));
  std::vector<uint8_t> u8(4, 200);
  write_tiff(d + "/u8.tiff", 2, 2, 1, SAMPLEFORMAT_UINT, u8);
  CHECK(read_image(d + "/u8.tiff").data[3] == 200.f);
  // Unsupported depth and NaN are refused by name.
  std::vector<int32_t> i32(4, 1);
  write_tiff(d + "/i32.tif", 2, 2, 1, SAMPLEFORMAT_INT, i32);
  CHECK(error_of([&] { read_image(d + "/i32.tif"); }).find("i32.tif: unsupported TIFF sample format") != std::string::npos);
  f32.assign(4, 1.f);
  f32[2] = std::nanf("");
  write_tiff(d + "/nan.tif", 2, 2, 1, SAMPLEFORMAT_IEEEFP, f32);
  CHECK(error_of([&] { read_image(d + "/nan.tif"); }).find("not finite") != std::string::npos);
  // Finite, but past what float32 sums and scales survive (a result of inf, exit 0, before).
  f32.assign(4, 1.f);
  f32[1] = 3e38f;
  write_tiff(d + "/huge.tif", 2, 2, 1, SAMPLEFORMAT_IEEEFP, f32);
  CHECK(error_of([&] { read_image(d + "/huge.tif"); }).find("huge.tif: value 3e+38 at frame 0, channel 0, pixel (0, 1) is beyond 1e30") !=
        std::string::npos);
  f32[1] = 1e30f;  // the limit itself is accepted
  write_tiff(d + "/limit.tif", 2, 2, 1, SAMPLEFORMAT_IEEEFP, f32);
  CHECK(read_image(d + "/limit.tif").data[1] == 1e30f);
}

TEST_CASE("TIFF stacks: every page a frame, thumbnails skipped, a page of another size refused by number") {
  const std::string d = test::tmp_dir("tiff_stack");
  write_tiff_stack(d + "/stack.tif", {{4, 6}, {4, 6}, {4, 6}});
  Video v = read_image(d + "/stack.tif");
  REQUIRE(v.shape == Shape{3, 1, 4, 6});
  CHECK(v.full_scale == 65535.f);
  for (int k = 0; k < 3; ++k) CHECK(v.at(k, 0, 3, 5) == float(1000 * k + 23));
  CHECK(read_frames(d + "/stack.tif").shape.frames == 3);  // --meas FILE: the stack is the video
  write_tiff_stack(d + "/thumb.tif", {{4, 6}, {2, 3}, {4, 6}}, 1);
  v = read_image(d + "/thumb.tif");
  REQUIRE(v.shape == Shape{2, 1, 4, 6});
  CHECK(v.at(1, 0, 0, 0) == 2000.f);  // the third page, after the thumbnail
  write_tiff_stack(d + "/mixed.tif", {{4, 6}, {4, 6}, {5, 6}});
  const std::string e = error_of([&] { read_image(d + "/mixed.tif"); });
  CHECK(e.find("mixed.tif: page 3 of 3: is 6x5") != std::string::npos);
  CHECK(e.find("the first page 6x4") != std::string::npos);
  // In a folder of frames each file must still be one image.
  const std::string f = test::tmp_dir("tiff_stack_folder");
  write_tiff_stack(f + "/frame_000.tif", {{4, 6}, {4, 6}});
  CHECK(error_of([&] { read_frames(f); }).find("must be a single image, got 2 frames") != std::string::npos);
}

TEST_CASE(".npy float32, uint16, (H,W,C) and (N,H,W,C)") {
  const std::string d = test::tmp_dir("npy");
  std::vector<float> f(2 * 3 * 4 * 3);
  for (size_t i = 0; i < f.size(); ++i) f[i] = float(i);
  write_npy(d + "/video.npy", "<f4", "(2, 3, 4, 3)", f.data(), f.size() * 4);
  Video v = read_image(d + "/video.npy");
  REQUIRE(v.shape == Shape{2, 3, 3, 4});
  CHECK(v.at(1, 2, 0, 1) == float(((1 * 3 + 0) * 4 + 1) * 3 + 2));  // interleaved -> planar
  std::vector<uint16_t> u(5 * 2, 7);
  write_npy(d + "/img.npy", "<u2", "(5, 2)", u.data(), u.size() * 2);
  v = read_image(d + "/img.npy");
  CHECK(v.shape == Shape{1, 1, 5, 2});
  CHECK(v.data[9] == 7.f);
  write_npy(d + "/short.npy", "<f4", "(5, 2)", f.data(), 12);
  CHECK(error_of([&] { read_image(d + "/short.npy"); }).find("truncated") != std::string::npos);
  write_npy(d + "/int.npy", "<i4", "(2, 2)", f.data(), 16);
  CHECK(error_of([&] { read_image(d + "/int.npy"); }).find("dtype '<i4' not supported") != std::string::npos);
  write_npy(d + "/5d.npy", "<f4", "(1, 1, 1, 1, 1)", f.data(), 4);
  CHECK(error_of([&] { read_image(d + "/5d.npy"); }).find("shape") != std::string::npos);
}

// A version-2 .npy (a 4-byte header length) with this dictionary text, padded to `pad` bytes.
void write_npy2(const std::string& path, const std::string& dict, size_t pad, const void* data, size_t bytes) {
  std::string header = dict;
  while (header.size() + 1 < pad || (12 + header.size() + 1) % 64) header += ' ';
  header += '\n';
  std::ofstream f(path, std::ios::binary);
  f.write("\x93NUMPY\x02\x00", 8);
  const uint32_t n = uint32_t(header.size());
  for (int i = 0; i < 4; ++i) f.put(char((n >> (8 * i)) & 0xff));
  f << header;
  f.write(static_cast<const char*>(data), std::streamsize(bytes));
}

TEST_CASE(".npy headers up to the 1 MiB the reader allows: read or refused, never a crash") {
  // The format allows long headers; a header parsed by std::regex (recursing per character)
  // crashed the reader at about 40 KB (before 2026-12-25).
  const std::string d = test::tmp_dir("npy_long");
  std::vector<float> f(6, 2.f);
  write_npy2(d + "/pad.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", 900000, f.data(), 24);
  Video v = read_image(d + "/pad.npy");
  CHECK(v.shape == Shape{1, 1, 2, 3});
  CHECK(v.data[5] == 2.f);
  const std::string blanks(300000, ' ');
  write_npy2(d + "/spaced.npy", "{'descr':" + blanks + "'<f4', 'fortran_order':" + blanks + "False, 'shape': (2," + blanks + "3), }", 0,
             f.data(), 24);
  CHECK(read_image(d + "/spaced.npy").shape == Shape{1, 1, 2, 3});
  write_npy2(d + "/descr.npy", "{'descr': '" + std::string(200000, 'x') + "', 'fortran_order': False, 'shape': (2, 3), }", 0, f.data(), 24);
  const std::string e1 = error_of([&] { read_image(d + "/descr.npy"); });
  CHECK(e1.find("descr.npy: .npy dtype") != std::string::npos);
  CHECK(e1.size() < 400);  // the message quotes a short part of it
  write_npy2(d + "/shape.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::string(200000, '7') + "), }", 0, f.data(), 24);
  const std::string e2 = error_of([&] { read_image(d + "/shape.npy"); });
  CHECK(e2.find("is not a list of non-negative integers") != std::string::npos);
  CHECK(e2.size() < 400);
  write_npy2(d + "/open.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3" + blanks, 0, f.data(), 24);
  CHECK(error_of([&] { read_image(d + "/open.npy"); }).find("has no 'shape'") != std::string::npos);
  write_npy2(d + "/fortran.npy", "{'descr': '<f4', 'fortran_order':" + blanks + "True, 'shape': (2, 3), }", 0, f.data(), 24);
  CHECK(error_of([&] { read_image(d + "/fortran.npy"); }).find("Fortran-ordered") != std::string::npos);
}

TEST_CASE("bad files get a clear error that names them") {
  const std::string d = test::tmp_dir("bad");
  CHECK(error_of([&] { read_image(d + "/missing.png"); }).find("missing.png: no such file") != std::string::npos);
  { std::ofstream(d + "/empty.png"); }
  CHECK(error_of([&] { read_image(d + "/empty.png"); }).find("empty.png: not a readable PNG") != std::string::npos);
  { std::ofstream(d + "/junk.tif") << "this is not a tiff"; }
  CHECK(error_of([&] { read_image(d + "/junk.tif"); }).find("junk.tif: not a readable TIFF") != std::string::npos);
  { std::ofstream(d + "/junk.npy") << "nope"; }
  CHECK(error_of([&] { read_image(d + "/junk.npy"); }).find("bad magic") != std::string::npos);
  { std::ofstream(d + "/x.jpg") << "x"; }
  CHECK(error_of([&] { read_image(d + "/x.jpg"); }).find("unsupported file type '.jpg'") != std::string::npos);
  // A PNG cut short after its header.
  Video v(Shape{1, 1, 32, 32}, 0.5f);
  write_png(d + "/whole.png", v, 0, 8, 1.f);
  {
    std::ifstream in(d + "/whole.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(d + "/cut.png", std::ios::binary) << bytes.substr(0, 60);
  }
  CHECK(error_of([&] { read_image(d + "/cut.png"); }).find("cut.png: corrupt PNG") != std::string::npos);
  // A chunk whose length field claims 2 GB in a 100-byte file (found by tools/fuzz: stb_image
  // grew its buffer to the claim before reading): refused from the chunk walk, before stb.
  {
    std::ifstream in(d + "/whole.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    const size_t idat = bytes.find("IDAT");
    REQUIRE(idat != std::string::npos);
    bytes.replace(idat - 4, 4, std::string("\x7c\x75\x31\x17", 4));
    std::ofstream(d + "/claim.png", std::ios::binary) << bytes;
  }
  const std::string claim = error_of([&] { read_image(d + "/claim.png"); });
  CHECK(claim.find("claim.png: corrupt PNG (chunk 'IDAT'") != std::string::npos);
  CHECK(claim.find("claims 2088055063 bytes") != std::string::npos);
  // A write that fails is a write error (exit 5), not bad input: the commands refuse such a path
  // before any work (plan_output_file), so this is what the disk said at the end.
  try {
    write_png(d + "/no/such/dir/out.png", v, 0, 8, 1.f);
    FAIL("wrote into a missing folder");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::WriteFailed);
    CHECK(std::string(e.what()).find("cannot create it (No such file or directory)") != std::string::npos);
  }
}

TEST_CASE("folders of frames: sorted by name, shapes must agree, empty is an error") {
  const std::string d = test::tmp_dir("frames");
  for (int i : {2, 0, 1}) {
    Video v(Shape{1, 1, 4, 5}, float(i) / 4.f);
    write_png(d + "/frame_00" + std::to_string(i) + ".png", v, 0, 16, 1.f);
  }
  { std::ofstream(d + "/notes.txt") << "ignored"; }
  const Video v = read_frames(d);
  REQUIRE(v.shape == Shape{3, 1, 4, 5});
  CHECK(v.at(0, 0, 0, 0) == 0.f);
  CHECK(v.at(2, 0, 0, 0) == 32768.f);  // round(0.5 * 65535)
  write_png(d + "/frame_003.png", Video(Shape{1, 1, 5, 5}), 0, 8, 1.f);
  CHECK(error_of([&] { read_frames(d); }).find("frame_003.png: shape") != std::string::npos);
  const std::string e = test::tmp_dir("empty_frames");
  CHECK(error_of([&] { read_frames(e); }).find("holds no frames") != std::string::npos);
}

TEST_CASE("background, downsampling and normalisation") {
  Video v(Shape{1, 1, 20, 20}, 10.f);
  v.at(0, 0, 17, 17) = 50.f;
  subtract_background(v, parse_background("corner"), "v");
  CHECK(v.at(0, 0, 0, 0) == 0.f);
  CHECK(v.at(0, 0, 17, 17) == 40.f);
  Video w(Shape{1, 1, 4, 6}, 3.f);
  subtract_background(w, parse_background("5"), "w");
  CHECK(w.data[0] == 0.f);  // clipped at zero
  CHECK(error_of([&] { subtract_background(w, parse_background("corner"), "small.png"); }).find("small.png") != std::string::npos);
  CHECK(error_of([&] { parse_background("blue"); }).find("blue") != std::string::npos);

  Video d(Shape{1, 1, 5, 9});
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 9; ++x) d.at(0, 0, y, x) = float(y * 9 + x);
  const Video h = downsample(d, 4, "d");
  REQUIRE(h.shape == Shape{1, 1, 1, 2});  // trailing rows and columns dropped
  CHECK(h.at(0, 0, 0, 0) == doctest::Approx((0 + 3) / 2.0 + 9 * 1.5));
  const Video t = downsample(d, 3, "d");  // any integer factor: 3x3 boxes
  REQUIRE(t.shape == Shape{1, 1, 1, 3});
  CHECK(t.at(0, 0, 0, 2) == doctest::Approx(7 + 9.0));  // the box's centre (row 1, column 7)
  CHECK(error_of([&] { downsample(d, 65, "d.tif"); }).find("an integer from 1 to 64") != std::string::npos);
  CHECK(error_of([&] { downsample(d, 8, "d.tif"); }).find("too small") != std::string::npos);

  Video n(Shape{2, 1, 1, 2});
  n.data = {1.f, 2.f, 3.f, 4.f};
  CHECK(normalise(n, Norm::Max, "n") == doctest::Approx(0.25f));
  CHECK(n.data[3] == 1.f);
  Video z(Shape{1, 1, 2, 2});
  CHECK(error_of([&] { normalise(z, Norm::L2, "zeros.tif"); }).find("zeros.tif") != std::string::npos);
}

TEST_CASE("the real DiffuserCam tutorial PSF and capture load and prepare") {
  const std::string dir = STINR_SHARED_DATA "/diffusercam";
  if (!fs::exists(dir + "/psf_sample.tif")) {
    MESSAGE("skipped: ../shared/data/diffusercam is not present");
    return;
  }
  Video psf = read_image(dir + "/psf_sample.tif"), raw = read_image(dir + "/rawdata_hand_sample.tif");
  REQUIRE(psf.shape == Shape{1, 1, 1200, 1600});
  REQUIRE(raw.shape == psf.shape);
  float pmax = 0;
  for (float x : psf.data) pmax = std::max(pmax, x);
  CHECK(pmax == 65520.f);  // 12-bit data shifted left by 4, as its README says
  CHECK(clipped_values(psf) == 192);  // the tutorial's PSF: a plateau of 192 values at 65520
  CHECK(clipped_values(raw) == 0);
  for (Video* v : {&psf, &raw}) {
    subtract_background(*v, parse_background("corner"), "tutorial");
    *v = downsample(*v, 4, "tutorial");
    normalise(*v, Norm::L2, "tutorial");
  }
  CHECK(psf.shape == Shape{1, 1, 300, 400});
  double s = 0;
  for (float x : raw.data) s += double(x) * x;
  CHECK(s == doctest::Approx(1.0));
}

TEST_CASE("PSF and measurements are checked against each other") {
  const std::string d = test::tmp_dir("pair");
  Video psf(Shape{1, 1, 16, 16}, 0.f), meas(Shape{1, 1, 16, 16}, 0.25f), wide(Shape{1, 1, 16, 20}, 0.25f);
  psf.at(0, 0, 8, 8) = 1.f;
  write_png(d + "/psf.png", psf, 0, 16, 1.f);
  write_png(d + "/meas.png", meas, 0, 16, 1.f);
  write_png(d + "/wide.png", wide, 0, 16, 1.f);
  Video rgb(Shape{1, 3, 16, 16}, 0.5f);
  write_png(d + "/rgb.png", rgb, 0, 16, 1.f);
  const PrepareOptions opt{};
  const DataPair p = load_pair(d + "/psf.png", d + "/meas.png", opt);
  CHECK(p.psf.at(0, 0, 8, 8) == doctest::Approx(1.f));  // normalised to sum 1
  CHECK(p.meas.shape == Shape{1, 1, 16, 16});
  const std::string size = error_of([&] { load_pair(d + "/psf.png", d + "/wide.png", opt); });
  CHECK(size.find("psf.png is 16x16 but measurement") != std::string::npos);
  CHECK(size.find("wide.png is 16x20") != std::string::npos);
  CHECK(error_of([&] { load_pair(d + "/rgb.png", d + "/meas.png", opt); }).find("has 3 channels") != std::string::npos);
  const DataPair mono_for_rgb = load_pair(d + "/psf.png", d + "/rgb.png", opt);
  CHECK(mono_for_rgb.psf.shape == Shape{1, 3, 16, 16});  // a mono PSF serves every channel
  write_png(d + "/black.png", Video(Shape{1, 1, 16, 16}), 0, 8, 1.f);
  CHECK(error_of([&] { load_pair(d + "/black.png", d + "/meas.png", opt); }).find("all zero") != std::string::npos);
  CHECK(error_of([&] { load_pair(d + "/psf.png", d + "/nothing", opt); }).find("nothing: no such file") != std::string::npos);
}

TEST_CASE("preprocessing for real captures: region background, dark frame, flips, BGR") {
  Video v(Shape{2, 1, 6, 8}, 4.f);
  v.at(1, 0, 0, 0) = 8.f, v.at(1, 0, 0, 1) = 8.f;  // frame 1's region (row 0, columns 0-1) is brighter
  Video r = v;
  subtract_background(r, region_background(0, 1, 0, 2), "v");
  CHECK(r.at(0, 0, 3, 3) == 0.f);  // 4 - 4
  CHECK(r.at(1, 0, 0, 0) == 0.f);  // 8 - 8 (each frame its own mean)
  CHECK(r.at(1, 0, 3, 3) == 0.f);  // 4 - 8, clipped
  CHECK(error_of([&] { region_background(3, 2, 0, 1); }).find("R0 < R1") != std::string::npos);
  Video small = v;
  CHECK(error_of([&] { subtract_background(small, region_background(0, 9, 0, 2), "small.png"); }).find("small.png") !=
        std::string::npos);

  Video dark(Shape{1, 1, 6, 8}, 1.f);
  dark.at(0, 0, 2, 2) = 10.f;
  Video m = v;
  subtract_frame(m, dark, "meas", "dark.png");
  CHECK(m.at(0, 0, 0, 0) == 3.f);
  CHECK(m.at(1, 0, 2, 2) == 0.f);  // clipped at 0
  CHECK(error_of([&] { subtract_frame(m, Video(Shape{1, 1, 6, 7}), "meas", "dark.png"); }).find("dark.png") !=
        std::string::npos);

  Video g(Shape{1, 3, 2, 3});
  for (size_t i = 0; i < g.data.size(); ++i) g.data[i] = float(i);
  const Video ud = flip(g, Flip::UpDown), lr = flip(g, Flip::LeftRight), both = flip(g, Flip::Both);
  CHECK(ud.at(0, 1, 0, 2) == g.at(0, 1, 1, 2));
  CHECK(lr.at(0, 2, 1, 0) == g.at(0, 2, 1, 2));
  CHECK(both.at(0, 0, 0, 0) == g.at(0, 0, 1, 2));
  CHECK(flip(both, Flip::Both).data == g.data);
  CHECK(parse_flip("lr") == Flip::LeftRight);
  CHECK(error_of([&] { parse_flip("sideways"); }).find("sideways") != std::string::npos);
  const Video bgr = reverse_channels(g);
  CHECK(bgr.at(0, 0, 1, 1) == g.at(0, 2, 1, 1));
  CHECK(bgr.at(0, 1, 1, 1) == g.at(0, 1, 1, 1));
}

TEST_CASE("load_pair: flip, BGR and a dark frame on both files, a PSF at twice the size, saturation counts") {
  const std::string d = test::tmp_dir("pair_prep");
  // A 16-bit colour PSF at 32x32 with two saturated values, measurements at 16x16.
  Video psf(Shape{1, 3, 32, 32}, 0.f);
  psf.at(0, 0, 4, 6) = 1.f, psf.at(0, 2, 20, 10) = 1.f, psf.at(0, 1, 8, 8) = 0.5f;
  write_png(d + "/psf.png", psf, 0, 16, 1.f);
  Video meas(Shape{1, 3, 16, 16}, 0.f);
  for (int c = 0; c < 3; ++c) meas.at(0, c, 1, 2) = 0.1f * float(c + 1);
  write_png(d + "/meas.png", meas, 0, 16, 1.f);
  Video dark(Shape{1, 3, 16, 16}, 0.f);
  dark.at(0, 0, 1, 2) = 0.05f;
  write_png(d + "/dark.png", dark, 0, 16, 1.f);
  PrepareOptions opt;
  const DataPair plain = load_pair(d + "/psf.png", d + "/meas.png", opt);
  CHECK(plain.psf_resized == 2);  // 32x32 onto 16x16: box-downsampled by 2
  CHECK(plain.psf.shape == Shape{1, 3, 16, 16});
  CHECK(plain.psf.at(0, 0, 2, 3) == doctest::Approx(1.f));  // sum 1 per channel after the resize
  CHECK(plain.psf_saturated == 2);
  opt.flip = Flip::Both, opt.bgr = true, opt.dark = d + "/dark.png";
  const DataPair p = load_pair(d + "/psf.png", d + "/meas.png", opt);
  // Channel 0 of the result is the file's channel 2 (BGR), flipped both ways: (1, 2) -> (14, 13).
  CHECK(p.meas.at(0, 0, 14, 13) == doctest::Approx(0.3f * 65535).epsilon(1e-4));
  CHECK(p.meas.at(0, 2, 14, 13) == doctest::Approx((0.1f - 0.05f) * 65535).epsilon(1e-3));  // the dark frame subtracted
  CHECK(p.psf.at(0, 2, 13, 12) == doctest::Approx(1.f));  // the file's channel 0 at (2, 3), flipped
  opt.dark = d + "/psf.png";  // a dark frame of the wrong size
  CHECK(error_of([&] { load_pair(d + "/psf.png", d + "/meas.png", opt); }).find("the dark frame") != std::string::npos);
  PrepareOptions own;
  own.psf_downsample = 4;  // the PSF's own factor: 8x8, not the measurements' size
  CHECK(error_of([&] { load_pair(d + "/psf.png", d + "/meas.png", own); }).find("psf-downsample") != std::string::npos);
  own.psf_downsample = 2;
  CHECK(load_pair(d + "/psf.png", d + "/meas.png", own).psf_resized == 1);
}

TEST_CASE("display: a percentile clip and a gamma for pictures, the data untouched") {
  Video v(Shape{1, 1, 10, 10}, 0.1f);
  v.at(0, 0, 0, 0) = 100.f;  // one bright spot
  CHECK(display_scale(v, {}) == doctest::Approx(0.01f));  // 100th percentile: the spot
  CHECK(display_scale(v, {99, 1}) == doctest::Approx(10.f));  // 99th: the rest
  const Video lin = display_frames(v, {99, 1}), lifted = display_frames(v, {99, 2});
  CHECK(lin.at(0, 0, 5, 5) == doctest::Approx(1.f));
  CHECK(lin.at(0, 0, 0, 0) == 1.f);  // clipped
  Video half(Shape{1, 1, 1, 2});
  half.data = {0.25f, 1.f};
  CHECK(display_frames(half, {100, 2}).data[0] == doctest::Approx(0.5f));  // 0.25^(1/2)
  CHECK(display_frames(half, {100, 1}).data[0] == 0.25f);
  half.data[0] = -1.f;
  CHECK(display_frames(half, {100, 1}).data[0] == 0.f);
  CHECK(v.at(0, 0, 0, 0) == 100.f);
  (void)lifted;
}

TEST_CASE(".npy videos: F x H x W x C float32 that read back as written") {
  const std::string d = test::tmp_dir("npy_video");
  Video v(Shape{2, 3, 4, 5});
  for (size_t i = 0; i < v.data.size(); ++i) v.data[i] = float(i) * 0.5f;
  write_npy_video(d + "/v.npy", v);
  const Video r = read_image(d + "/v.npy");
  REQUIRE(r.shape == v.shape);
  CHECK(r.data == v.data);
  Video m(Shape{3, 2, 4, 5}, 1.5f);  // a motion field: C = 2 is written, read_image takes 1 or 3 only
  write_npy_video(d + "/m.npy", m);
  CHECK(fs::file_size(d + "/m.npy") == 128 + 3 * 4 * 5 * 2 * 4);
}

TEST_CASE("Json::parse reads back what dump writes, and names the offset of an error") {
  Json j = Json::object();
  Json arr = Json::array();
  arr.push(1.5).push(-2e-7).push("a \"quoted\"\nline\t\\").push(true).push(nullptr).push(Json::object());
  j.set("name", "case 1").set("n", 42).set("values", arr).set("nan", std::nan(""));
  for (int indent : {0, 2}) {
    const Json r = Json::parse(j.dump(indent), "test.json");
    CHECK(r.dump() == j.dump());
    CHECK(r["name"].str() == "case 1");
    CHECK(r["n"].number() == 42);
    CHECK(r["values"].items().size() == 6);
    CHECK(r["values"].items()[1].number() == doctest::Approx(-2e-7));
    CHECK(r["values"].items()[2].str() == "a \"quoted\"\nline\t\\");
    CHECK(r["values"].items()[3].boolean());
    CHECK(r["nan"].is_null());               // a non-finite number was written as null
    CHECK(r["nan"].number(-1) == -1);
    CHECK(r["missing"].is_null());
    CHECK(!r.has("missing"));
  }
  for (const char* bad : {"", "{", "{\"a\" 1}", "[1,]", "{\"a\": 1} x", "\"open", "[1 2]", "tru"}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH_AS(Json::parse(bad, "bad.json"), doctest::Contains("bad.json"), Error);
  }
}

TEST_CASE("plots: the data inside the axes, a marked step, a shaded warm start, a refusal of nothing to draw") {
  PlotSeries s{"loss", {1, 50, 100}, {1.0, 0.1, 0.01}, plot_colour(0)};
  PlotSpec spec;
  spec.log_y = true;
  spec.marks.push_back({60, "kept"});
  spec.spans.push_back({-100, 0, "warm start"});
  const Video v = plot_lines({s}, spec);
  REQUIRE(v.shape.channels == 3);
  CHECK(v.shape.width == spec.width);
  CHECK(v.shape.height == spec.height);
  // The span covers x in [-100, 0], half of the x range [-100, 100] before padding: a pixel at a
  // quarter of the width, half way down, is the shade; the same row at three quarters is not.
  auto rgb = [&](int x, int y) { return std::array<float, 3>{v.at(0, 0, y, x), v.at(0, 1, y, x), v.at(0, 2, y, x)}; };
  bool shaded = false, clear_right = true;
  for (int x = spec.width / 5; x < spec.width * 3 / 10; ++x) {
    const auto c = rgb(x, spec.height / 2);
    shaded = shaded || (std::fabs(c[0] - 0.90f) < 0.02f && std::fabs(c[2] - 0.93f) < 0.02f);
  }
  for (int x = spec.width * 7 / 10; x < spec.width * 3 / 4; ++x) {
    const auto c = rgb(x, spec.height / 2);
    clear_right = clear_right && !(std::fabs(c[0] - 0.90f) < 0.02f && std::fabs(c[2] - 0.93f) < 0.02f && c[0] < 0.95f);
  }
  CHECK(shaded);
  CHECK(clear_right);
  bool finite = true;
  for (float f : v.data) finite = finite && std::isfinite(f);
  CHECK(finite);
  // Nothing drawable (a log axis with values <= 0 only): refused by name.
  PlotSeries bad{"loss", {1, 2}, {0.0, -1.0}, plot_colour(0)};
  CHECK_THROWS_WITH_AS(plot_lines({bad}, spec), doctest::Contains("no series has a point"), Error);
}

namespace {
// Encodes `raw` (frames of w x h in ffmpeg's `in_fmt`) with ffmpeg, the independent writer.
bool ffmpeg_encode(const std::string& raw, const std::string& in_fmt, int w, int h, const std::vector<std::string>& codec,
                   const std::string& out) {
  std::vector<std::string> a = {io::find_program("ffmpeg"), "-nostdin", "-v", "error", "-y", "-f", "rawvideo", "-pix_fmt", in_fmt,
                                "-s", std::to_string(w) + "x" + std::to_string(h), "-i", raw};
  a.insert(a.end(), codec.begin(), codec.end());
  a.push_back(out);
  const io::ProgramOutput r = io::run_program(a, 1 << 20);
  if (r.exit_code != 0) MESSAGE("ffmpeg: " << r.err);
  return r.exit_code == 0;
}
}  // namespace

TEST_CASE("video files through ffmpeg: lossless codecs read with the stored values, lossy and YUV refused by name") {
  if (io::find_program("ffmpeg").empty() || io::find_program("ffprobe").empty()) {
    MESSAGE("skipped: no ffmpeg/ffprobe on PATH");
    return;
  }
  const std::string d = test::tmp_dir("video");
  const int W = 20, H = 12, F = 5;
  // 12-bit grey, little-endian 16-bit words, as a camera's raw stream: ffv1 in Matroska.
  std::vector<uint16_t> g(size_t(F) * H * W);
  for (size_t i = 0; i < g.size(); ++i) g[i] = uint16_t((i * 2654435761u) % 4096);
  { std::ofstream(d + "/g12.raw", std::ios::binary).write(reinterpret_cast<const char*>(g.data()), std::streamsize(g.size() * 2)); }
  REQUIRE(ffmpeg_encode(d + "/g12.raw", "gray12le", W, H, {"-c:v", "ffv1"}, d + "/g12.mkv"));
  const Video v = read_image(d + "/g12.mkv");
  REQUIRE(v.shape == Shape{F, 1, H, W});
  CHECK(v.full_scale == 4095.f);
  bool same = true;
  for (size_t i = 0; i < g.size(); ++i) same = same && v.data[i] == float(g[i]);
  CHECK(same);
  // A range of frames is decoded alone, and is those frames of the whole; the count comes from
  // the container before any decode; a range past it is refused.
  for (const auto& [first, count] : {std::pair{0, 1}, {2, 3}, {4, 1}, {1, 2}}) {
    CAPTURE(first);
    int total = 0;
    const Video part = read_frames(d + "/g12.mkv", first, count, &total);
    CHECK(total == F);
    REQUIRE(part.shape == Shape{count, 1, H, W});
    CHECK(part.full_scale == 4095.f);
    CHECK(std::equal(part.data.begin(), part.data.end(), v.data.begin() + size_t(first) * H * W));
  }
  CHECK_THROWS_WITH_AS(read_frames(d + "/g12.mkv", 3, 3, nullptr), doctest::Contains("frames 3-5 asked for, it holds 5"), Error);
  // 8-bit RGB, interleaved, through three lossless codecs (ffv1 stores it as bgr0, utvideo as
  // planar gbrp, png as rgb24): each reads back as the RGB values written.
  std::vector<uint8_t> rgb(size_t(F) * H * W * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t((i * 40503u) >> 3);
  { std::ofstream(d + "/rgb.raw", std::ios::binary).write(reinterpret_cast<const char*>(rgb.data()), std::streamsize(rgb.size())); }
  for (const auto& [codec, file] : {std::pair<std::string, std::string>{"ffv1", "rgb_ffv1.mkv"}, {"utvideo", "rgb_ut.avi"}, {"png", "rgb_png.mov"}}) {
    CAPTURE(codec);
    REQUIRE(ffmpeg_encode(d + "/rgb.raw", "rgb24", W, H, {"-c:v", codec}, d + "/" + file));
    const Video c = read_image(d + "/" + file);
    REQUIRE(c.shape == Shape{F, 3, H, W});
    CHECK(c.full_scale == 255.f);
    bool eq = true;
    for (int f = 0; f < F; ++f)
      for (int ch = 0; ch < 3; ++ch)
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x) eq = eq && c.at(f, ch, y, x) == float(rgb[((size_t(f) * H + y) * W + x) * 3 + ch]);
    CHECK(eq);
  }
  // A Bayer mosaic stream stays one channel (for --bayer to demosaic).
  REQUIRE(ffmpeg_encode(d + "/g12.raw", "bayer_rggb16le", W, H, {"-c:v", "rawvideo"}, d + "/bayer.nut"));
  const Video b = read_image(d + "/bayer.nut");
  CHECK(b.shape == Shape{F, 1, H, W});
  CHECK(b.data[7] == float(g[7]));
  // Refused, naming the file and the reason: a lossy codec, YUV samples, a file that is no video.
  REQUIRE(ffmpeg_encode(d + "/rgb.raw", "rgb24", W, H, {"-c:v", "mpeg4"}, d + "/lossy.mp4"));
  CHECK_THROWS_WITH_AS(read_image(d + "/lossy.mp4"), doctest::Contains("lossy.mp4: its video codec 'mpeg4' is lossy"), Error);
  REQUIRE(ffmpeg_encode(d + "/rgb.raw", "rgb24", W, H, {"-c:v", "ffv1", "-pix_fmt", "yuv420p"}, d + "/yuv.mkv"));
  CHECK_THROWS_WITH_AS(read_image(d + "/yuv.mkv"), doctest::Contains("pixel format 'yuv420p' is not read"), Error);
  { std::ofstream(d + "/text.mkv") << "not a video\n"; }
  CHECK_THROWS_WITH_AS(read_image(d + "/text.mkv"), doctest::Contains("text.mkv: ffprobe cannot read it"), Error);
}
