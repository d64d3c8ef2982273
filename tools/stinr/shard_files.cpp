#include "shard_files.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/durable_file.hpp"
#include "io/readers.hpp"
#include "io/sealed_json.hpp"
#include "exact_json.hpp"

namespace stinr::cli {
namespace {

std::string window_file(const std::string& dir, int k, const char* suffix) {
  char b[32];
  std::snprintf(b, sizeof b, "/window_%04d%s.npy", k, suffix);
  return dir + b;
}

Json history_json(const std::vector<pipeline::LossPoint>& h) {
  Json a = Json::array();
  for (const auto& p : h) {
    Json row = Json::array();  // non-finite values are written as null
    for (double v : {double(p.batch), double(p.iteration), p.seconds, p.data_residual, p.objective, p.psnr, p.ssim, p.held_out})
      row.push(v);
    a.push(row);
  }
  return a;
}

// A window array written, and its CRC-32 as read back from the disk (what merge will read).
std::string write_window(const std::string& file, const Video& v) {
  write_npy_video(file, v);
  return crc32_hex(crc32_of(read_text(file, size_t(1) << 34)));
}

// A file of the shard folder read whole, once: a regular file (a link, FIFO or device is named
// as such), its bytes those whose CRC-32 shard.json records. `listed` says why it should be there.
std::string read_checked(const std::string& dir, const std::string& file, const std::string& crc, const std::string& listed) {
  std::error_code ec;
  const auto st = std::filesystem::symlink_status(file, ec);
  if (!std::filesystem::exists(st))
    bad_input(dir + ": " + file + ", which its " + kShardManifest + " lists (" + listed + "), is missing (a " + kShardManifest +
              " copied from another shard's folder?)");
  if (std::filesystem::is_symlink(st)) bad_input(file + ": is a symbolic link; a shard's files are its own, not links");
  check_input_file(file, uint64_t(1) << 34);
  const std::string bytes = read_text(file, size_t(1) << 34);
  if (const std::string got = crc32_hex(crc32_of(bytes)); got != crc)
    bad_input(file + ": its bytes are not the ones its shard wrote (crc32 " + got + ", " + kShardManifest + " says " + crc +
              "): damaged, replaced or edited; run that shard again");
  return bytes;
}

// A window array read back: its bytes must be the ones shard.json's checksum names (a zeroed,
// reordered or another window's file is refused), then its shape the window's and every value
// finite and within what a reconstruction holds.
Video read_window(const std::string& dir, const std::string& file, const std::string& crc, bool motion, const Shape& want,
                  const std::string& what) {
  const Video v = io::read_npy_bytes(read_checked(dir, file, crc, what), file, motion);  // the bytes checked, not a second read
  if (!(v.shape == want)) bad_input(file + ": " + v.shape.str() + ", not " + what);
  for (size_t i = 0; i < v.data.size(); ++i)
    if (!(std::fabs(v.data[i]) <= 1e30f))
      bad_input(file + ": value " + std::to_string(i) + " is " + std::to_string(v.data[i]) + ", not a finite value a reconstruction holds");
  return v;
}

std::vector<pipeline::LossPoint> read_history(const ExactFields& r, const Json& j) {
  std::vector<pipeline::LossPoint> h;
  const Json& rows = r.at(j, "history");
  if (rows.type() != Json::Type::Array) r.bad("history", "is not a list of points");
  for (const Json& row : rows.items()) {
    if (row.type() != Json::Type::Array || row.items().size() != 8) r.bad("history", "holds a point that is not 8 values");
    double d[8];
    for (int k = 0; k < 8; ++k) {
      const Json& x = row.items()[size_t(k)];
      if (!x.is_null() && x.type() != Json::Type::Number) r.bad("history", "holds a value that is not a number");
      d[k] = x.number(NAN);
    }
    // batch, step and seconds as a run writes them; each measure finite in its range, or null
    // (not measured).
    auto in = [&](double x, double lo, double hi) { return std::isnan(x) || (x >= lo && x <= hi); };
    if (!(d[0] >= 0 && d[0] <= 1e9 && d[1] >= 0 && d[1] <= 1e9 && d[0] == std::floor(d[0]) && d[1] == std::floor(d[1])) ||
        !in(d[2], 0, 1e12) || !in(d[3], 0, 1e30) || !in(d[4], -1e30, 1e30) || !in(d[5], -1e3, 1e3) || !in(d[6], -1, 1) ||
        !in(d[7], 0, 1e30))
      r.bad("history", "holds a point out of range (batch and step 0 to 1e9, seconds >= 0, residual and held-out loss >= 0, "
                       "PSNR within 1000 dB, SSIM in [-1, 1])");
    pipeline::LossPoint p;
    p.batch = int(d[0]), p.iteration = int(d[1]), p.seconds = d[2], p.data_residual = d[3], p.objective = d[4];
    p.psnr = d[5], p.ssim = d[6], p.held_out = d[7];
    h.push_back(p);
  }
  return h;
}

}  // namespace

std::vector<std::string> identity_args(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    bool dropped = false;
    for (const char* flag : {"--out", "--shard", "--checkpoint-every", "--device", "--resume"}) {
      const std::string f = flag;
      if (a == f) {
        ++i, dropped = true;  // and its value
        break;
      }
      if (a.rfind(f + "=", 0) == 0) {
        dropped = true;
        break;
      }
    }
    if (!dropped) out.push_back(a);
  }
  return out;
}

void write_shard(const std::string& dir, const ShardFolder& s) {
  const ShardIdentity& id = s.id;
  const pipeline::InrResult& r = s.inr;
  Json m = Json::object();
  m.set("made_by", "stinr reconstruct --shard").set("stinr_version", id.version).set("commit", id.commit);
  m.set("shard", s.index).set("shards", id.count).set("first_window", s.first).set("end_window", s.end);
  m.set("frames", id.frames).set("channels", id.channels).set("height", id.height).set("width", id.width);
  m.set("window", id.window).set("overlap", id.overlap).set("motion", id.motion);
  m.set("inputs", id.inputs).set("options", id.options).set("command", id.command).set("device", s.device);
  m.set("measurement_max", hex_float(double(s.ymax))).set("zero_residual", hex_float(s.zero_residual));
  Json windows = Json::array();
  for (const pipeline::WindowOutput& p : r.parts) {
    Json w = Json::object(), res = Json::array();
    for (double v : p.frame_residual) res.push(hex_float(v));
    w.set("index", p.index).set("f0", p.f0).set("frames", p.rec.shape.frames).set("steps", p.steps).set("frame_residuals", res);
    w.set("crc32", write_window(window_file(dir, p.index, ""), p.rec));
    if (!p.motion.data.empty()) w.set("motion_crc32", write_window(window_file(dir, p.index, "_motion"), p.motion));
    windows.push(w);
  }
  m.set("windows", windows);
  m.set("steps", r.steps).set("rollbacks", r.rollbacks).set("early_stops", r.early_stops).set("seconds", r.seconds);
  m.set("held_out_step", r.held_out_step).set("warm_start_steps", r.warm_start_steps);
  m.set("ceiling_fraction", r.ceiling_fraction).set("parameters", double(r.parameters)).set("final_loss", r.final_loss);
  m.set("history", history_json(r.history)).set("plan", s.plan).set("record", s.record);
  const std::vector<float>& pv = r.parameter_values;  // written as parameters.f32 beside it
  m.set("parameters_crc32", pv.empty() ? Json() : Json(crc32_hex(crc32_of(pv.data(), pv.size() * sizeof(float)))));
  write_text(dir + "/" + kShardManifest, sealed_dump(m));
}

ShardFolder read_shard(const std::string& dir) {
  const std::string path = dir + "/" + kShardManifest;
  {
    std::error_code ec;
    const auto st = std::filesystem::symlink_status(path, ec);
    if (!std::filesystem::exists(st))
      bad_input(dir + ": not a shard folder (no " + kShardManifest + "; a shard that has not finished has none yet)");
    if (std::filesystem::is_symlink(st)) bad_input(path + ": is a symbolic link; a shard's files are its own, not links");
    check_input_file(path, size_t(256) << 20);  // a FIFO or device named as such
  }
  const Json j = parse_sealed(read_text(path, size_t(256) << 20), path);
  const ExactFields r(path);
  if (r.text(j, "made_by") != "stinr reconstruct --shard") r.bad("made_by", "is not stinr reconstruct --shard");
  ShardFolder s;
  ShardIdentity& id = s.id;
  id.version = r.text(j, "stinr_version"), id.commit = r.text(j, "commit");
  id.count = r.whole(j, "shards", 1, 1e6);
  s.index = r.whole(j, "shard", 0, id.count - 1);
  id.frames = r.whole(j, "frames", 1, 1e9), id.channels = r.whole(j, "channels", 1, 3);
  id.height = r.whole(j, "height", 1, 1e5), id.width = r.whole(j, "width", 1, 1e5);
  id.window = r.whole(j, "window", 1, id.frames), id.overlap = r.whole(j, "overlap", 0, id.window / 2);
  // The windows' count before they are listed (a damaged file could claim a billion).
  const double stride = id.window - id.overlap, count = id.window >= id.frames ? 1 : 1 + std::ceil((id.frames - id.window) / stride);
  if (count > 1e6) r.bad("frames", "and window give " + std::to_string(long(count)) + " windows, more than a run can have (1e6)");
  id.motion = r.at(j, "motion").boolean();
  id.inputs = r.at(j, "inputs"), id.options = r.at(j, "options"), id.command = r.at(j, "command");
  s.device = r.text(j, "device");
  const int windows = int(pipeline::window_spans(id.frames, id.window, id.overlap).size());
  s.first = r.whole(j, "first_window", 0, windows - 1), s.end = r.whole(j, "end_window", s.first + 1, windows);
  s.ymax = float(r.exact_in(j, "measurement_max", 1e-30, 1e30, "a positive scale"));
  s.zero_residual = r.exact_in(j, "zero_residual", 0, 1e300, "a residual >= 0");
  pipeline::InrResult& ir = s.inr;
  ir.spans = pipeline::window_spans(id.frames, id.window, id.overlap);
  ir.window = id.window, ir.overlap = windows > 1 ? id.overlap : 0;
  ir.config.motion = id.motion;
  const std::vector<Json>& ws = r.at(j, "windows").items();
  if (int(ws.size()) != s.end - s.first) r.bad("windows", "does not list the shard's " + std::to_string(s.end - s.first));
  for (int k = s.first; k < s.end; ++k) {
    const Json& w = ws[size_t(k - s.first)];
    const pipeline::WindowSpan& span = ir.spans[size_t(k)];
    pipeline::WindowOutput p;
    p.index = r.whole(w, "index", k, k), p.f0 = r.whole(w, "f0", span.f0, span.f0);
    r.whole(w, "frames", span.n, span.n);
    p.steps = r.whole(w, "steps", 0, 1e9);
    for (const Json& v : r.at(w, "frame_residuals").items()) {
      p.frame_residual.push_back(r.hex(v, "frame_residuals"));
      if (!(p.frame_residual.back() >= 0)) r.bad("frame_residuals", "of window " + std::to_string(k) + " holds a negative residual");
    }
    if (p.frame_residual.size() != size_t(span.n)) r.bad("frame_residuals", "of window " + std::to_string(k) + " is not one per frame");
    const std::string wk = "window " + std::to_string(k) + "'s ";
    p.rec = read_window(dir, window_file(dir, k, ""), r.text(w, "crc32"), false, Shape{span.n, id.channels, id.height, id.width},
                        wk + "frames");
    if (id.motion)
      p.motion = read_window(dir, window_file(dir, k, "_motion"), r.text(w, "motion_crc32"), true,
                             Shape{span.n, 2, id.height, id.width}, wk + "motion");
    ir.parts.push_back(std::move(p));
  }
  ir.steps = r.whole(j, "steps", 0, 1e9), ir.rollbacks = r.whole(j, "rollbacks", 0, 1e9);
  ir.early_stops = r.whole(j, "early_stops", 0, 1e9), ir.windows = s.end - s.first;
  ir.seconds = r.number_in(j, "seconds", 0, 1e12), ir.held_out_step = r.whole(j, "held_out_step", 0, 1e9);
  ir.warm_start_steps = r.whole(j, "warm_start_steps", 0, 1e9), ir.ceiling_fraction = r.number_in(j, "ceiling_fraction", 0, 1);
  ir.parameters = size_t(r.number_in(j, "parameters", 0, 1e12));
  if (double(ir.parameters) != r.at(j, "parameters").number(-1)) r.bad("parameters", "is not a whole count");
  ir.final_loss = r.at(j, "final_loss").is_null() ? 0 : r.number_in(j, "final_loss", 0, 1e300);
  ir.history = read_history(r, j);
  s.plan = r.at(j, "plan"), s.record = r.at(j, "record");
  if (!s.plan.is_null() && s.plan.type() != Json::Type::Object) r.bad("plan", "is not a plan");
  if (const Json& pc = r.at(j, "parameters_crc32"); !pc.is_null())
    s.parameter_bytes = read_checked(dir, dir + "/parameters.f32", r.text(j, "parameters_crc32"), "the parameters");
  {  // what merge writes the frames with: the ranges reconstruct's own flags take
    const ExactFields f(path + ": record.files");
    if (s.record.type() != Json::Type::Object) r.bad("record", "is not the shard's run record");
    const Json& files = r.at(s.record, "files");
    f.number_in(files, "display_gamma", 0.1, 10), f.number_in(files, "display_clip", 1e-9, 100), f.number_in(files, "fps", 0.1, 240);
    if (f.at(files, "save_npy").type() != Json::Type::Bool) f.bad("save_npy", "is not true or false");
    if (const Json& v = f.at(files, "video"); !v.is_null() && v.type() != Json::Type::String) f.bad("video", "is not a file name");
  }
  return s;
}

}  // namespace stinr::cli
