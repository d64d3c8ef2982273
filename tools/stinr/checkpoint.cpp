#include "checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"

namespace stinr::cli {
namespace fs = std::filesystem;
namespace {

constexpr int kVersion = 5;  // 2: the plateau test's state; 3: dense motion fields, validation; 4: the loss history; 5: the output ceiling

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
    if (fs::exists(fs::path(dir) / "state.txt", ec)) {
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
  const OutputFolder dir{checkpoint_dir(out), true, kCheckpointMaker};
  publish_folder(dir, "{}", [&](const std::string& tmp) {
    write_text(tmp + "/args.txt", argl);
    write_text(tmp + "/state.txt", text);
    write_floats(tmp + "/arrays.f32", a);
  });
}

void write_floats(const std::string& path, const std::vector<float>& v) {
  write_text(path, std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float)));
}

std::vector<std::string> read_checkpoint_args(const std::string& out) {
  const std::string path = checkpoint_dir(out) + "/args.txt";
  std::ifstream f(path);
  if (!f) bad_input("--resume " + out + ": no checkpoint (" + path + " is missing)");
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
  const std::string dir = checkpoint_dir(out), path = dir + "/state.txt";
  std::ifstream f(path);
  if (!f) bad_input("--resume " + out + ": no checkpoint (" + path + " is missing)");
  std::map<std::string, std::string> kv;
  for (std::string line; std::getline(f, line);) {
    const size_t sp = line.find(' ');
    if (sp != std::string::npos) kv[line.substr(0, sp)] = line.substr(sp + 1);
  }
  auto num = [&](const char* key) -> std::string {
    auto it = kv.find(key);
    if (it == kv.end()) bad_input(path + ": damaged checkpoint (no '" + key + "')");
    return it->second;
  };
  auto i64 = [&](const char* key) { return std::stoll(num(key)); };
  auto u64 = [&](const char* key) { return std::stoull(num(key)); };
  auto dbl = [&](const char* key) { return std::strtod(num(key).c_str(), nullptr); };
  auto ints = [&](const char* key) {
    std::istringstream in(num(key));
    size_t n = 0;
    in >> n;
    std::vector<int> v(n);
    for (int& x : v) in >> x;
    if (!in) bad_input(path + ": damaged checkpoint ('" + key + "')");
    return v;
  };
  InrCheckpoint c;
  try {
    if (i64("version") != kVersion) bad_input(path + ": checkpoint format " + num("version") + ", this stinr reads " + std::to_string(kVersion));
    c.inputs_hash = u64("inputs_hash");
    c.window_f0 = int(i64("window_f0")), c.steps_done = int(i64("steps_done")), c.rollbacks = int(i64("rollbacks"));
    c.best_loss = dbl("best_loss"), c.residual = dbl("residual"), c.output_scale = float(dbl("output_scale"));
    c.plateau_best = dbl("plateau_best"), c.plateau_step = int(i64("plateau_step"));
    c.holdout_best = dbl("holdout_best"), c.holdout_step = int(i64("holdout_step"));
    InrState& s = c.state;
    s.k = int(i64("k")), s.shuffle_state = u64("shuffle_state"), s.order_pos = u64("order_pos");
    s.lr_scale = float(dbl("lr_scale"));
    s.order = ints("order"), s.last_batch = ints("last_batch");
    c.seconds = dbl("seconds");
    {
      std::istringstream in(num("history"));
      size_t n = 0;
      in >> n;
      for (size_t i = 0; i < n && in; ++i) {
        std::string f[7];
        for (auto& x : f) in >> x;
        auto d = [&](int k) { return std::strtod(f[k].c_str(), nullptr); };
        pipeline::LossPoint p;
        p.batch = int(d(0)), p.iteration = int(d(1)), p.seconds = d(2), p.data_residual = d(3), p.objective = d(4);
        p.psnr = d(5), p.ssim = d(6);
        c.history.push_back(p);
      }
      if (!in) bad_input(path + ": damaged checkpoint ('history')");
    }
    const size_t np = u64("params"), ne = u64("ema"), nr = u64("rec"), nm = u64("motion"), nh = u64("holdout_params");
    const size_t total = 3 * np + ne + nr + nm + nh;
    std::ifstream af(dir + "/arrays.f32", std::ios::binary);
    std::vector<float> a(total);
    if (!af || !af.read(reinterpret_cast<char*>(a.data()), std::streamsize(total * 4)))
      bad_input(dir + "/arrays.f32: missing or shorter than state.txt says");
    size_t at = 0;
    auto take = [&](size_t n) {
      std::vector<float> v(a.begin() + long(at), a.begin() + long(at + n));
      at += n;
      return v;
    };
    s.params = take(np), s.adam_m = take(np), s.adam_v = take(np), s.ema = take(ne), c.rec = take(nr), c.motion = take(nm), c.holdout_params = take(nh);
  } catch (const std::logic_error&) {  // stoll and friends on a damaged line
    bad_input(path + ": damaged checkpoint");
  }
  return c;
}

}  // namespace stinr::cli
