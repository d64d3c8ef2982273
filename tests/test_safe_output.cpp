// The output policy (io/safe_output.hpp) and durable files (io/durable_file.hpp) as a library:
// what may be replaced, by whom, and how a killed publish is repaired. The command-line view of
// the same rules is tests/cli/robustness.sh, sections 1-3b.
#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/video.hpp"
#include "helpers.hpp"
#include "io/durable_file.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "io/sealed_json.hpp"

using namespace stinr;
using stinr::test::tmp_dir;
namespace fs = std::filesystem;

namespace {
void put(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
std::string get(const std::string& path) {
  std::ifstream f(path);
  return std::string(std::istreambuf_iterator<char>(f), {});
}
// A folder published as `made_by` would publish it, holding one frame.
void publish(const std::string& path, const std::string& made_by) {
  OutputFolder out = plan_output_folder(path, {}, false, made_by);
  publish_folder(out, "{}", [](const std::string& tmp) { put(tmp + "/frame_000.png", "x"); });
}
}  // namespace

TEST_CASE("a folder is replaced without force only when it is the same maker's, unchanged") {
  const std::string d = tmp_dir("safe_output_folders");
  publish(d + "/rec", "stinr reconstruct");
  CHECK(not_own_folder(d + "/rec", "stinr reconstruct").empty());
  CHECK(folder_marker(d + "/rec").made_by == "stinr reconstruct");
  CHECK(get(d + "/rec/.stinr-output").find("\"frame_000.png\"") != std::string::npos);  // its files listed
  CHECK_NOTHROW(publish(d + "/rec", "stinr reconstruct"));
  // Another command's output, and one someone added a file to: force only.
  CHECK(not_own_folder(d + "/rec", "stinr simulate").find("holds the output of 'stinr reconstruct'") != std::string::npos);
  CHECK_THROWS_WITH_AS(plan_output_folder(d + "/rec", {}, false, "stinr simulate"),
                       doctest::Contains("pass --force to replace it"), Error);
  put(d + "/rec/notes.txt", "mine");
  CHECK(not_own_folder(d + "/rec", "stinr reconstruct") == "holds files stinr did not write there (notes.txt)");
  CHECK_THROWS_AS(plan_output_folder(d + "/rec", {}, false, "stinr reconstruct"), Error);
  CHECK(plan_output_folder(d + "/rec", {}, true, "stinr reconstruct").replaces);
  CHECK(get(d + "/rec/notes.txt") == "mine");  // planning touches nothing
  // Never inside an input folder, force or not.
  fs::create_directories(d + "/meas");
  CHECK_THROWS_WITH_AS(plan_output_folder(d + "/meas/sub", {d + "/meas"}, true, "stinr reconstruct"),
                       doctest::Contains("is inside the input folder"), Error);
  // An empty folder is anyone's.
  fs::create_directories(d + "/empty");
  CHECK(not_own_folder(d + "/empty", "stinr demo").empty());
}

TEST_CASE("a single file is replaced without force only when its maker wrote it") {
  const std::string d = tmp_dir("safe_output_files");
  Video v(Shape{1, 1, 4, 4}, 0.5f);
  write_png(d + "/m.png", v, 0, 8, 1.f, "stinr montage");
  write_png(d + "/frame.png", v, 0, 8, 1.f);
  CHECK(file_made_by(d + "/m.png") == "stinr montage");
  CHECK(file_made_by(d + "/frame.png").empty());
  CHECK(read_image(d + "/m.png").shape.width == 4);  // the text chunk leaves the picture readable
  CHECK(plan_output_file("--out", d + "/m.png", {}, "stinr montage") == d + "/m.png");
  CHECK_THROWS_WITH_AS(plan_output_file("--out", d + "/frame.png", {}, "stinr montage", false, "--force"),
                       doctest::Contains("is not a file stinr wrote; choose another name, or pass --force"), Error);
  CHECK_NOTHROW(plan_output_file("--out", d + "/frame.png", {}, "stinr montage", true));
  put(d + "/metrics.json", "{\"made_by\": \"stinr reconstruct\", \"method\": \"fista\"}\n");
  put(d + "/old.json", "{\"method\": \"fista\", \"backend\": \"cpu\", \"seconds_total\": 1}\n");  // before made_by
  put(d + "/notes.json", "{\"method\": \"mine\"}\n");
  CHECK(file_made_by(d + "/metrics.json") == "stinr reconstruct");
  CHECK(file_made_by(d + "/old.json") == "stinr reconstruct");
  CHECK(file_made_by(d + "/notes.json").empty());
  CHECK_THROWS_WITH_AS(plan_output_file("--metrics-json", d + "/m.png", {}, "stinr reconstruct"),
                       doctest::Contains("was written by 'stinr montage', not by 'stinr reconstruct'"), Error);
  // A symlink, even with force; inside an input folder, even with force.
  fs::create_symlink(d + "/metrics.json", d + "/link.json");
  CHECK_THROWS_WITH_AS(plan_output_file("--metrics-json", d + "/link.json", {}, "stinr reconstruct", true),
                       doctest::Contains("symbolic link"), Error);
  fs::create_directories(d + "/in");
  CHECK_THROWS_WITH_AS(plan_output_file("--out", d + "/in/x.png", {d + "/in"}, "stinr montage", true),
                       doctest::Contains("is inside the input folder"), Error);
}

TEST_CASE("a publish killed between its two renames is repaired by the next plan") {
  const std::string d = tmp_dir("safe_output_recover");
  publish(d + "/out", "stinr reconstruct");
  // The old output aside, the complete new one not yet in place, the process gone.
  fs::rename(d + "/out", d + "/out.stinr-old-99999999");
  fs::create_directories(d + "/out.stinr-new-99999999");
  put(d + "/out.stinr-new-99999999/frame_000.png", "new");
  put(d + "/out.stinr-new-99999999/.stinr-output", "{\"made_by\": \"stinr reconstruct\"}\n");
  const OutputFolder o = plan_output_folder(d + "/out", {}, false, "stinr reconstruct");
  CHECK(o.recovered.find("put back from out.stinr-new-99999999") != std::string::npos);
  CHECK(get(d + "/out/frame_000.png") == "new");
  CHECK(!fs::exists(d + "/out.stinr-old-99999999"));
  // An incomplete new one (no marker) is not put back: the old one is.
  fs::rename(d + "/out", d + "/out.stinr-old-99999998");
  fs::create_directories(d + "/out.stinr-new-99999998");
  plan_output_folder(d + "/out", {}, false, "stinr reconstruct");
  CHECK(get(d + "/out/frame_000.png") == "new");
  CHECK(!fs::exists(d + "/out.stinr-new-99999998"));
  // A live process's temporaries are left alone.
  const std::string live = d + "/out.stinr-new-" + std::to_string(getpid());
  fs::create_directories(live);
  CHECK(plan_output_folder(d + "/out", {}, false, "stinr reconstruct").recovered.empty());
  CHECK(fs::exists(live));
}

TEST_CASE("a durable file is whole or absent, and its checksum is zlib's CRC-32") {
  const std::string d = tmp_dir("durable_file");
  write_file_durably(d + "/a.bin", "first");
  write_file_durably(d + "/a.bin", "second");
  CHECK(get(d + "/a.bin") == "second");
  CHECK(!fs::exists(d + "/a.bin.part-" + std::to_string(getpid())));
  CHECK(crc32_of(std::string("123456789")) == 0xCBF43926u);  // the CRC-32 check value
  CHECK(crc32_of(std::string()) == 0u);
  CHECK(process_alive(getpid()));
  CHECK(!process_alive(99999999));
}

TEST_CASE("one run at a time holds an output's lock") {
  const std::string d = tmp_dir("output_lock");
  {
    OutputLock a(d + "/out");
    CHECK(get(d + "/out.lock") == "stinr lock pid " + std::to_string(getpid()) + "\n");
    CHECK_THROWS_WITH_AS(OutputLock(d + "/out"), doctest::Contains("another stinr run is writing it (pid"), Error);
  }
  CHECK(!fs::exists(d + "/out.lock"));  // removed at the end
  put(d + "/out.lock", "my notes");
  CHECK_THROWS_WITH_AS(OutputLock(d + "/out"), doctest::Contains("stinr did not write it"), Error);
  CHECK(get(d + "/out.lock") == "my notes");
}

TEST_CASE("a sealed JSON file reads back; an edit, a reformat or a missing seal is refused by name") {
  Json j = Json::object();
  j.set("made_by", "test").set("x", "0x1p-3").set("list", Json::array().push(1.0).push(2.0));
  const std::string text = sealed_dump(j);
  CHECK(text.size() > 10);
  CHECK(text.substr(text.size() - 4) == "\"\n}\n");
  const Json back = parse_sealed(text, "s.json");
  CHECK(back["x"].str() == "0x1p-3");
  CHECK(back["list"].items().size() == 2);
  std::string edited = text;
  edited.replace(edited.find("0x1p-3"), 6, "0x1p-2");
  CHECK_THROWS_WITH(parse_sealed(edited, "s.json"), doctest::Contains("s.json: its contents do not match their checksum"));
  CHECK_THROWS_WITH(parse_sealed(j.dump(2) + "\n", "s.json"), doctest::Contains("s.json: has no checksum"));
  CHECK_THROWS_WITH(parse_sealed(text + " ", "s.json"), doctest::Contains("has no checksum"));
  CHECK_THROWS_WITH(parse_sealed("", "s.json"), doctest::Contains("has no checksum"));
}

TEST_CASE("JSON strings take whole, shortest UTF-8 sequences only") {
  CHECK(Json::parse("\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"", "j").str() == "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80");
  for (const char* bad : {"\"\xff\xfe\"", "\"\xc0\x80\"", "\"\xe0\x80\x80\"", "\"\xed\xa0\x80\"", "\"\xf4\x90\x80\x80\"",
                          "\"\xc3\"", "\"\xe2\x82\""}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH(Json::parse(bad, "j"), doctest::Contains("invalid UTF-8 in a string"));
  }
}
