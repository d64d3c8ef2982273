#include "checkpoint.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/json.hpp"
#include "io/durable_file.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"

namespace stinr::cli {
namespace fs = std::filesystem;
namespace {

// 2: the plateau test's state; 3: dense motion fields, validation; 4: the loss history; 5: the
// output ceiling; 6: one file with a checksum per section, written in one rename.
constexpr int kVersion = 6;
constexpr const char* kFile = "checkpoint.bin";
constexpr uint64_t kMaxCheckpointBytes = uint64_t(64) << 30;

std::string hex32(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "%08x", v);
  return b;
}

// "NAME BYTES CRC32\n" then the bytes.
std::string section(const std::string& name, const std::string& bytes) {
  return name + " " + std::to_string(bytes.size()) + " " + hex32(crc32_of(bytes)) + "\n" + bytes;
}

// The sections of a checkpoint file, each checked against its size and checksum before it is
// used; BadInput naming the file and what is damaged.
std::map<std::string, std::string> read_sections(const std::string& path) {
  const std::string all = read_text(path, kMaxCheckpointBytes);
  auto damaged = [&](const std::string& what) -> std::map<std::string, std::string> {
    bad_input(path + ": damaged checkpoint (" + what + "); it cannot be resumed: start again with --force");
  };
  const std::string magic = "stinr checkpoint ";
  size_t at = all.find('\n');
  if (all.compare(0, magic.size(), magic) != 0 || at == std::string::npos) return damaged("not a stinr checkpoint");
  const std::string version = all.substr(magic.size(), at - magic.size());
  if (version != std::to_string(kVersion))
    bad_input(path + ": checkpoint format " + version.substr(0, 20) + ", this stinr reads " + std::to_string(kVersion) +
              "; start again with --force");
  ++at;
  std::map<std::string, std::string> out;
  for (const char* name : {"args", "state", "arrays"}) {
    const size_t eol = all.find('\n', at);
    if (eol == std::string::npos) return damaged("the " + std::string(name) + " section is missing");
    std::istringstream head(all.substr(at, eol - at));
    std::string got, crc;
    unsigned long long n = 0;
    if (!(head >> got >> n >> crc) || got != name) return damaged("the " + std::string(name) + " section's header");
    if (n > all.size() - (eol + 1)) return damaged("the " + std::string(name) + " section is shorter than its header says");
    std::string bytes = all.substr(eol + 1, size_t(n));
    if (hex32(crc32_of(bytes)) != crc) return damaged("the " + std::string(name) + " section's checksum does not match");
    out[name] = std::move(bytes);
    at = eol + 1 + size_t(n);
  }
  if (all.compare(at, std::string::npos, "end " + hex32(crc32_of(all.data(), at)) + "\n") != 0)
    return damaged("its end or overall checksum");
  return out;
}

std::string hex(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

template <class T>
std::string join(const std::vector<T>& v) {
  std::string s = std::to_string(v.size());
  for (const T& x : v) {
    s += ' ';
    s += std::to_string(x);
  }
  return s;
}

void put(std::vector<float>& a, const std::vector<float>& v) { a.insert(a.end(), v.begin(), v.end()); }

}  // namespace

std::string checkpoint_dir(const std::string& out) {
  std::string o = out;
  while (o.size() > 1 && o.back() == '/') o.pop_back();
  return o + ".checkpoint";
}

void clean_checkpoint_temporaries(const std::string& out) {
  const std::string dir = checkpoint_dir(out);
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (dead_temporary(e.path().filename().string(), kFile)) {
      std::error_code e2;
      fs::remove(e.path(), e2);
    }
}

void plan_checkpoint(const std::string& out, const std::vector<std::string>& inputs, bool force) {
  const std::string dir = checkpoint_dir(out);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  const std::string where = "; --out " + out + " keeps its checkpoint there";
  if (fs::exists(st) && st.type() != fs::file_type::directory)
    bad_input(dir + ": exists and is not a folder" + where + ": move it away (nothing was changed)");
  if (fs::exists(st) && !force) {
    if (const std::string why = not_own_folder(dir, kCheckpointMaker); !why.empty())
      bad_input(dir + ": " + why + where + ": move it away, or pass --force to replace it (nothing was changed)");
    if (fs::exists(fs::path(dir) / "state.txt", ec) && !fs::exists(fs::path(dir) / kFile, ec))
      bad_input(dir + ": holds the checkpoint of an earlier run, in the format of an earlier stinr (5), which this one "
                "cannot resume; pass --force to discard it and start again (nothing was changed)");
    if (fs::exists(fs::path(dir) / kFile, ec)) {
      std::string step;
      try {
        const InrCheckpoint c = read_checkpoint(out);
        step = " (step " + std::to_string(c.steps_done + c.state.k) + ")";
      } catch (const Error&) {
      }
      bad_input(dir + ": holds the checkpoint of an earlier run" + step + "; continue it with: stinr reconstruct --resume " +
                out + ", or pass --force to discard it and start again (nothing was changed)");
    }
  }
  // The rules every output keeps (not the current folder, an input, inside an input folder).
  plan_output_folder(dir, inputs, true, kCheckpointMaker, "the checkpoint folder of --out " + out + ",");
  // Only a run that goes ahead removes a killed run's temporaries: a refused one changes nothing.
  clean_checkpoint_temporaries(out);
}

void remove_checkpoint(const std::string& out) {
  const std::string dir = checkpoint_dir(out);
  std::error_code ec;
  if (fs::is_directory(fs::symlink_status(dir, ec)) && folder_marker(dir).made_by == kCheckpointMaker)
    fs::remove_all(dir, ec);
}

uint64_t hash_inputs(const std::vector<std::string>& paths) {
  uint64_t h = 1469598103934665603ull;
  auto feed = [&](const std::string& file) {
    std::ifstream f(file, std::ios::binary);
    char buf[65536];
    while (f.read(buf, sizeof buf) || f.gcount() > 0) {
      for (std::streamsize i = 0; i < f.gcount(); ++i) h = (h ^ uint8_t(buf[i])) * 1099511628211ull;
      if (!f) break;
    }
    for (char c : fs::path(file).filename().string()) h = (h ^ uint8_t(c)) * 1099511628211ull;
  };
  for (const std::string& p : paths) {
    if (p.empty()) continue;
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(p, ec))
        if (e.is_regular_file()) files.push_back(e.path().string());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) feed(f);
    } else {
      feed(p);
    }
  }
  return h;
}

void write_checkpoint(const std::string& out, const std::vector<std::string>& args, const InrCheckpoint& c) {
  const InrState& s = c.state;
  std::string text = "version " + std::to_string(kVersion) + "\n";
  text += "inputs_hash " + std::to_string(c.inputs_hash) + "\n";
  text += "window_f0 " + std::to_string(c.window_f0) + "\nsteps_done " + std::to_string(c.steps_done) + "\n";
  text += "rollbacks " + std::to_string(c.rollbacks) + "\nbest_loss " + hex(c.best_loss) + "\n";
  text += "residual " + hex(c.residual) + "\noutput_scale " + hex(c.output_scale) + "\n";
  text += "plateau_best " + hex(c.plateau_best) + "\nplateau_step " + std::to_string(c.plateau_step) + "\n";
  text += "holdout_best " + hex(c.holdout_best) + "\nholdout_step " + std::to_string(c.holdout_step) + "\n";
  text += "k " + std::to_string(s.k) + "\nshuffle_state " + std::to_string(s.shuffle_state) + "\n";
  text += "order_pos " + std::to_string(s.order_pos) + "\nlr_scale " + hex(s.lr_scale) + "\n";
  text += "order " + join(s.order) + "\nlast_batch " + join(s.last_batch) + "\n";
  text += "params " + std::to_string(s.params.size()) + "\nema " + std::to_string(s.ema.size()) + "\n";
  text += "rec " + std::to_string(c.rec.size()) + "\nmotion " + std::to_string(c.motion.size()) + "\n";
  text += "holdout_params " + std::to_string(c.holdout_params.size()) + "\n";
  text += "seconds " + hex(c.seconds) + "\nhistory " + std::to_string(c.history.size());
  for (const auto& p : c.history)
    for (double v : {double(p.batch), double(p.iteration), p.seconds, p.data_residual, p.objective, p.psnr, p.ssim}) {
      text += ' ';
      text += hex(v);
    }
  text += "\n";
  std::vector<float> a;
  put(a, s.params), put(a, s.adam_m), put(a, s.adam_v), put(a, s.ema), put(a, c.rec), put(a, c.motion), put(a, c.holdout_params);
  std::string argl;
  for (const std::string& x : args) argl += x + "\n";
  std::string file = "stinr checkpoint " + std::to_string(kVersion) + "\n" + section("args", argl) + section("state", text) +
                     section("arrays", std::string(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(float)));
  file += "end " + hex32(crc32_of(file)) + "\n";
  const std::string dir = checkpoint_dir(out);
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) {  // the first checkpoint of this run (planned: absent or ours)
    fs::create_directory(dir, ec);
    if (ec) bad_input(dir + ": cannot create the checkpoint folder (" + ec.message() + ")");
    Json m = Json::object();
    m.set("made_by", kCheckpointMaker).set("files", Json::array().push(kFile));
    write_text(dir + "/" + kMarker, m.dump() + "\n");
  }
  write_file_durably(dir + "/" + kFile, file);  // one rename: the old checkpoint or the new, whole
}

void write_floats(const std::string& path, const std::vector<float>& v) {
  write_text(path, std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float)));
}

std::vector<std::string> read_checkpoint_args(const std::string& out) {
  const std::string path = checkpoint_dir(out) + "/" + kFile;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec)) && fs::exists(checkpoint_dir(out) + "/state.txt", ec))
    bad_input("--resume " + out + ": " + checkpoint_dir(out) + " holds a checkpoint in the format of an earlier stinr (5); "
              "this one reads format " + std::to_string(kVersion) + " and cannot continue it: start again with --force");
  if (!fs::exists(fs::symlink_status(path, ec))) bad_input("--resume " + out + ": no checkpoint (" + path + " is missing)");
  std::istringstream f(read_sections(path)["args"]);
  std::vector<std::string> a;
  for (std::string line; std::getline(f, line);) a.push_back(line);
  return a;
}

ResumeCommandLine resume_command_line(const std::vector<std::string>& given) {
  std::string dir, device;
  bool has_device = false;
  std::vector<std::string> others;
  for (size_t i = 0; i < given.size(); ++i) {
    if (given[i] == "--resume" && i + 1 < given.size()) dir = given[++i];
    else if (given[i].rfind("--resume=", 0) == 0) dir = given[i].substr(9);
    else if (given[i] == "--device" && i + 1 < given.size()) device = given[++i], has_device = true;
    else if (given[i] != "reconstruct") others.push_back(given[i]);
  }
  if (dir.empty()) bad_input("--resume needs the output folder of the run to continue");
  if (!others.empty())
    bad_input("--resume " + dir + ": the other options come from the checkpoint; only --device may be given (got " +
              others.front() + ")");
  ResumeCommandLine r;
  r.recorded = read_checkpoint_args(dir);
  if (has_device)
    for (size_t i = 0; i + 1 < r.recorded.size(); ++i)
      if (r.recorded[i] == "--device") r.recorded.erase(r.recorded.begin() + long(i), r.recorded.begin() + long(i) + 2);
  r.parse = r.recorded;
  if (has_device) r.parse.insert(r.parse.end(), {"--device", device});
  r.parse.insert(r.parse.end(), {"--resume", dir});
  return r;
}

InrCheckpoint read_checkpoint(const std::string& out) {
  const std::string dir = checkpoint_dir(out), path = dir + "/" + kFile;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) bad_input("--resume " + out + ": no checkpoint (" + path + " is missing)");
  std::map<std::string, std::string> sec = read_sections(path);
  std::map<std::string, std::string> kv;
  {
    std::istringstream f(sec["state"]);
    for (std::string line; std::getline(f, line);) {
      const size_t sp = line.find(' ');
      if (sp != std::string::npos) kv[line.substr(0, sp)] = line.substr(sp + 1);
    }
  }
  // Every value is checked against what a run can write before anything is sized by it.
  auto damaged = [&](const std::string& key, const std::string& why) {
    bad_input(path + ": damaged checkpoint ('" + key + "' " + why + "); it cannot be resumed: start again with --force");
  };
  auto num = [&](const char* key) -> std::string {
    auto it = kv.find(key);
    if (it == kv.end()) damaged(key, "is missing");
    return it->second;
  };
  auto whole = [&](const char* key, long long lo, long long hi) -> long long {
    const std::string v = num(key);
    char* end = nullptr;
    errno = 0;
    const long long x = std::strtoll(v.c_str(), &end, 10);
    if (v.empty() || *end || errno || x < lo || x > hi) damaged(key, "is " + v.substr(0, 40) + ", not an integer in [" +
                                                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
  };
  auto u64 = [&](const char* key) -> uint64_t {
    const std::string v = num(key);
    char* end = nullptr;
    errno = 0;
    const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
    if (v.empty() || v[0] == '-' || *end || errno) damaged(key, "is not an unsigned integer");
    return x;
  };
  // A float as C99 hex; `inf_ok`: +infinity is a state a run writes (no loss checked yet).
  auto real = [&](const char* key, double lo, double hi, bool inf_ok = false) -> double {
    const std::string v = num(key);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end || std::isnan(x) || (std::isinf(x) && !(inf_ok && x > 0)) || (std::isfinite(x) && (x < lo || x > hi)))
      damaged(key, "is " + v.substr(0, 40) + ", out of range");
    return x;
  };
  constexpr long long kBig = 1000000000LL;  // steps, frames, counts: far above any run
  auto ints = [&](const char* key, long long hi) {
    std::istringstream in(num(key));
    long long n = -1;
    in >> n;
    if (!in || n < 0 || n > kBig) damaged(key, "has a bad count");
    std::vector<int> v(size_t(std::min<long long>(n, kBig)));
    for (int& x : v) {
      long long y = -1;
      in >> y;
      if (!in || y < 0 || y > hi) damaged(key, "holds a value out of range");
      x = int(y);
    }
    std::string rest;
    if (in >> rest) damaged(key, "holds more values than its count");
    return v;
  };
  InrCheckpoint c;
  c.inputs_hash = u64("inputs_hash");
  c.window_f0 = int(whole("window_f0", 0, kBig)), c.steps_done = int(whole("steps_done", 0, kBig));
  c.rollbacks = int(whole("rollbacks", 0, kBig));
  c.best_loss = real("best_loss", 0, 1e300, true), c.residual = real("residual", 0, 1e300);
  c.output_scale = float(real("output_scale", 1e-30, 1e30));
  InrState& st = c.state;
  st.k = int(whole("k", 0, kBig));
  c.plateau_best = real("plateau_best", 0, 1e300, true), c.plateau_step = int(whole("plateau_step", 0, st.k));
  c.holdout_best = real("holdout_best", 0, 1e300, true), c.holdout_step = int(whole("holdout_step", 0, st.k));
  st.shuffle_state = u64("shuffle_state"), st.order_pos = u64("order_pos");
  st.lr_scale = float(real("lr_scale", 1e-30, 1));
  st.order = ints("order", kBig), st.last_batch = ints("last_batch", kBig);
  if (st.order_pos > st.order.size()) damaged("order_pos", "is past the frame order");
  for (int x : st.last_batch)
    if (x >= int(std::max<size_t>(st.order.size(), 1))) damaged("last_batch", "names a frame past the order");
  c.seconds = real("seconds", 0, 1e12);
  {
    std::istringstream in(num("history"));
    long long n = -1;
    in >> n;
    if (!in || n < 0 || n > kBig) damaged("history", "has a bad count");
    for (long long i = 0; i < n; ++i) {
      std::string f[7];
      for (auto& x : f) in >> x;
      if (!in) damaged("history", "is shorter than its count");
      double d[7];
      for (int k = 0; k < 7; ++k) {
        char* end = nullptr;
        d[k] = std::strtod(f[k].c_str(), &end);
        if (*end || (std::isnan(d[k]) && k < 5)) damaged("history", "holds a value that is not a number");
      }
      pipeline::LossPoint p;
      p.batch = int(d[0]), p.iteration = int(d[1]), p.seconds = d[2], p.data_residual = d[3], p.objective = d[4];
      p.psnr = d[5], p.ssim = d[6];
      c.history.push_back(p);
    }
  }
  // The arrays: their counts must add up to the section's bytes exactly, checked before they are split.
  const uint64_t np = u64("params"), ne = u64("ema"), nr = u64("rec"), nm = u64("motion"), nh = u64("holdout_params");
  const std::string& a = sec["arrays"];
  const long double total = 3.0L * np + ne + nr + nm + nh;
  if (total * 4 != (long double)a.size())
    damaged("params", "and the other counts need " + std::to_string((unsigned long long)(total * 4)) + " bytes, arrays holds " +
                          std::to_string(a.size()));
  if (np == 0) damaged("params", "is 0");
  if (ne != 0 && ne != np) damaged("ema", "is neither 0 nor the parameters' count");
  if (nh != 0 && nh != np) damaged("holdout_params", "is neither 0 nor the parameters' count");
  size_t at = 0;
  auto take = [&](uint64_t count) {
    const size_t n = size_t(count);
    std::vector<float> v(n);
    std::memcpy(v.data(), a.data() + at, n * sizeof(float));
    at += n * sizeof(float);
    for (float x : v)
      if (!std::isfinite(x)) damaged("arrays", "hold a value that is not finite");
    return v;
  };
  st.params = take(np), st.adam_m = take(np), st.adam_v = take(np), st.ema = take(ne), c.rec = take(nr), c.motion = take(nm);
  c.holdout_params = take(nh);
  return c;
}

}  // namespace stinr::cli
