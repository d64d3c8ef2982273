#include "run/checkpoint_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/settings.hpp"
#include "io/durable_file.hpp"
#include "io/image_io.hpp"
#include "pipeline/option_table.hpp"

namespace stinr::run {
namespace {

constexpr uint64_t kMaxCheckpointBytes = uint64_t(64) << 30;
constexpr const char* kMagic = "stinr checkpoint ";

// "NAME BYTES CRC32\n" then the bytes.
std::string section(const std::string& name, const std::string& bytes) {
  return name + " " + std::to_string(bytes.size()) + " " + crc32_hex(crc32_of(bytes)) + "\n" + bytes;
}

// The sections of a checkpoint file, each checked against its size and checksum before it is
// used; BadInput naming the file and what is damaged.
std::map<std::string, std::string> read_sections(const std::string& all, const std::string& path) {
  auto damaged = [&](const std::string& what) -> std::map<std::string, std::string> {
    bad_input(path + ": damaged checkpoint (" + what + "); it cannot be resumed: start the run again (reconstruct --force replaces it)");
  };
  const std::string magic = "stinr checkpoint ";
  size_t at = all.find('\n');
  if (all.compare(0, magic.size(), magic) != 0 || at == std::string::npos) return damaged("not a stinr checkpoint");
  const std::string version = all.substr(magic.size(), at - magic.size());
  if (version != std::to_string(kCheckpointFormat))
    bad_input(path + ": checkpoint format " + version.substr(0, 20) + ", this stinr reads " + std::to_string(kCheckpointFormat) +
              "; start the run again (reconstruct --force replaces it)");
  ++at;
  std::map<std::string, std::string> out;
  for (const char* name : {"options", "caller", "state", "arrays"}) {
    const size_t eol = all.find('\n', at);
    if (eol == std::string::npos) return damaged("the " + std::string(name) + " section is missing");
    std::istringstream head(all.substr(at, eol - at));
    std::string got, crc;
    unsigned long long n = 0;
    if (!(head >> got >> n >> crc) || got != name) return damaged("the " + std::string(name) + " section's header");
    if (n > all.size() - (eol + 1)) return damaged("the " + std::string(name) + " section is shorter than its header says");
    std::string bytes = all.substr(eol + 1, size_t(n));
    if (crc32_hex(crc32_of(bytes)) != crc) return damaged("the " + std::string(name) + " section's checksum does not match");
    out[name] = std::move(bytes);
    at = eol + 1 + size_t(n);
  }
  if (all.compare(at, std::string::npos, "end " + crc32_hex(crc32_of(all.data(), at)) + "\n") != 0)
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

// The history's lines (seven values a point, then the held-out losses apart).
std::string history_lines(const std::vector<pipeline::LossPoint>& history) {
  std::string text = "history " + std::to_string(history.size());
  for (const auto& p : history)
    for (double v : {double(p.batch), double(p.iteration), p.seconds, p.data_residual, p.objective, p.psnr, p.ssim}) {
      text += ' ';
      text += hex(v);
    }
  text += "\nheld_out " + std::to_string(history.size());
  for (const auto& p : history) text += ' ' + hex(p.held_out);
  return text + "\n";
}

// The sections after the header, and the end line.
std::string assemble(const CheckpointRecord& r, const std::string& state, const std::vector<float>& a) {
  std::string opts = "method " + r.options.method + "\n";
  for (const auto& [name, value] : pipeline::given_options(r.options)) opts += name + " " + value + "\n";
  std::string caller;
  for (const std::string& x : r.caller) caller += x + "\n";
  std::string file = "stinr checkpoint " + std::to_string(kCheckpointFormat) + "\n" + section("options", opts) + section("caller", caller) +
                     section("state", state) +
                     section("arrays", std::string(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(float)));
  file += "end " + crc32_hex(crc32_of(file)) + "\n";
  return file;
}

std::string encode_baseline(const CheckpointRecord& r) {
  const pipeline::BaselineCheckpoint& c = *r.baseline;
  const FistaState& s = c.state;
  std::string text = "version " + std::to_string(kCheckpointFormat) + "\nkind fista-st\n";
  text += "inputs_hash " + std::to_string(c.inputs_hash) + "\ntv " + hex(c.tv) + "\nwindow " + std::to_string(c.window) + "\n";
  text += "rollbacks " + std::to_string(c.rollbacks) + "\nwindow_rollbacks " + std::to_string(c.window_rollbacks) + "\n";
  text += "best_loss " + hex(c.best_loss) + "\nresidual " + hex(c.residual) + "\nzero_residual " + hex(c.zero_residual) + "\n";
  text += "k " + std::to_string(s.k) + "\nt " + hex(s.t) + "\nstep_scale " + hex(s.step_scale) + "\n";
  text += "x " + std::to_string(s.x.size()) + "\ndual " + std::to_string(s.dual.size()) + "\nrec " + std::to_string(c.rec.size()) + "\n";
  text += "seconds " + hex(c.seconds) + "\n" + history_lines(c.history);
  std::vector<float> a;
  put(a, s.x), put(a, s.x_prev), put(a, s.z), put(a, s.dual), put(a, c.rec);
  return assemble(r, text, a);
}

}  // namespace

std::string encode_checkpoint(const CheckpointRecord& r) {
  if (r.baseline) return encode_baseline(r);
  const InrCheckpoint& c = r.state;
  const InrState& s = c.state;
  std::string text = "version " + std::to_string(kCheckpointFormat) + "\n";
  text += "inputs_hash " + std::to_string(c.inputs_hash) + "\n";
  text += "window_f0 " + std::to_string(c.window_f0) + "\nsteps_done " + std::to_string(c.steps_done) + "\n";
  text += "rollbacks " + std::to_string(c.rollbacks) + "\nwindow_rollbacks " + std::to_string(c.window_rollbacks) + "\n";
  text += "best_loss " + hex(c.best_loss) + "\n";
  text += "window_steps " + join(c.window_steps) + "\nframe_residuals " + std::to_string(c.frame_residuals.size());
  for (double v : c.frame_residuals) text += ' ' + hex(v);
  text += "\n";
  text += "output_scale " + hex(c.output_scale) + "\n";
  text += "plateau_best " + hex(c.plateau_best) + "\nplateau_step " + std::to_string(c.plateau_step) + "\n";
  text += "holdout_best " + hex(c.holdout_best) + "\nholdout_step " + std::to_string(c.holdout_step) + "\n";
  text += "k " + std::to_string(s.k) + "\nshuffle_state " + std::to_string(s.shuffle_state) + "\n";
  text += "order_pos " + std::to_string(s.order_pos) + "\nlr_scale " + hex(s.lr_scale) + "\n";
  text += "order " + join(s.order) + "\nlast_batch " + join(s.last_batch) + "\n";
  text += "params " + std::to_string(s.params.size()) + "\nema " + std::to_string(s.ema.size()) + "\n";
  text += "rec " + std::to_string(c.rec.size()) + "\nmotion " + std::to_string(c.motion.size()) + "\n";
  text += "holdout_params " + std::to_string(c.holdout_params.size()) + "\n";
  // (The held-out losses apart: a key older readers skip; absent in older files: none.)
  text += "seconds " + hex(c.seconds) + "\n" + history_lines(c.history);
  std::vector<float> a;
  put(a, s.params), put(a, s.adam.m), put(a, s.adam.v), put(a, s.ema), put(a, c.rec), put(a, c.motion), put(a, c.holdout_params);
  return assemble(r, text, a);
}

namespace {

constexpr long long kBig = 1000000000LL;  // steps, frames, counts: far above any run

// The state section's KEY VALUE lines, each value checked against what a run can write before
// anything is sized by it.
class StateReader {
 public:
  StateReader(const std::string& text, const std::string& path) : path_(path) {
    std::istringstream f(text);
    for (std::string line; std::getline(f, line);) {
      const size_t sp = line.find(' ');
      if (sp != std::string::npos) kv_[line.substr(0, sp)] = line.substr(sp + 1);
    }
  }
  [[noreturn]] void damaged(const std::string& key, const std::string& why) const {
    bad_input(path_ + ": damaged checkpoint ('" + key + "' " + why + "); it cannot be resumed: start the run again (reconstruct --force replaces it)");
  }
  bool has(const char* key) const { return kv_.count(key) > 0; }
  const std::string& text(const char* key) const {
    auto it = kv_.find(key);
    if (it == kv_.end()) damaged(key, "is missing");
    return it->second;
  }
  long long whole(const char* key, long long lo, long long hi) const {
    const std::string& v = text(key);
    char* end = nullptr;
    errno = 0;
    const long long x = std::strtoll(v.c_str(), &end, 10);
    if (v.empty() || *end || errno || x < lo || x > hi) damaged(key, "is " + v.substr(0, 40) + ", not an integer in [" +
                                                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
  }
  uint64_t u64(const char* key) const {
    const std::string& v = text(key);
    char* end = nullptr;
    errno = 0;
    const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
    if (v.empty() || v[0] == '-' || *end || errno) damaged(key, "is not an unsigned integer");
    return x;
  }
  // A float as C99 hex; `inf_ok`: +infinity is a state a run writes (no loss checked yet).
  double real(const char* key, double lo, double hi, bool inf_ok = false) const {
    const std::string& v = text(key);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end || std::isnan(x) || (std::isinf(x) && !(inf_ok && x > 0)) || (std::isfinite(x) && (x < lo || x > hi)))
      damaged(key, "is " + v.substr(0, 40) + ", out of range");
    return x;
  }
  std::vector<int> ints(const char* key, long long hi) const {
    std::istringstream in(text(key));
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
  }
  // COUNT then COUNT finite values in [0, hi] (written as hex floats).
  std::vector<double> reals(const char* key, double hi) const {
    std::istringstream in(text(key));
    long long n = -1;
    in >> n;
    if (!in || n < 0 || n > kBig) damaged(key, "has a bad count");
    std::vector<double> v;
    for (long long i = 0; i < n; ++i) {
      std::string f;
      in >> f;
      char* end = nullptr;
      const double x = std::strtod(f.c_str(), &end);
      if (!in || *end || !std::isfinite(x) || x < 0 || x > hi) damaged(key, "holds a value out of range");
      v.push_back(x);
    }
    std::string rest;
    if (in >> rest) damaged(key, "holds more values than its count");
    return v;
  }
  std::vector<pipeline::LossPoint> history() const {
    std::vector<pipeline::LossPoint> h;
    std::istringstream in(text("history"));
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
        // NaN only where a point has no value: the residual (an INR step's unrendered) and the quality.
        if (*end || (std::isnan(d[k]) && k != 3 && k < 5)) damaged("history", "holds a value that is not a number");
      }
      pipeline::LossPoint p;
      p.batch = int(d[0]), p.iteration = int(d[1]), p.seconds = d[2], p.data_residual = d[3], p.objective = d[4];
      p.psnr = d[5], p.ssim = d[6];
      h.push_back(p);
    }
    if (has("held_out")) {
      std::istringstream ho(text("held_out"));
      long long m = -1;
      ho >> m;
      if (!ho || m != n) damaged("held_out", "does not count the history's points");
      for (auto& p : h) {
        std::string f;
        ho >> f;
        char* end = nullptr;
        p.held_out = std::strtod(f.c_str(), &end);
        if (!ho || *end) damaged("held_out", "holds a value that is not a number");
      }
    }
    return h;
  }

 private:
  std::string path_;
  std::map<std::string, std::string> kv_;
};

// The library's options, each read back exactly by the option table (a damaged value is refused).
void decode_options(const std::string& opts, const std::string& caller, const StateReader& r, CheckpointRecord& record) {
  std::istringstream f(opts);
  std::string line;
  if (!std::getline(f, line) || line.rfind("method ", 0) != 0) r.damaged("options", "lacks the method");
  record.options.method = line.substr(7);
  const auto& m = pipeline::methods();
  if (std::find(m.begin(), m.end(), record.options.method) == m.end()) r.damaged("options", "names no method");
  while (std::getline(f, line)) {
    const size_t sp = line.find(' ');
    if (sp == std::string::npos) r.damaged("options", "holds a line that is not NAME VALUE");
    try {
      pipeline::set_option_text(record.options, line.substr(0, sp), line.substr(sp + 1));
    } catch (const SettingError& e) {
      r.damaged("options", std::string("holds ") + e.what());
    }
  }
  std::istringstream g(caller);
  for (std::string l; std::getline(g, l);) record.caller.push_back(l);
}

// The arrays: their counts must add up to the section's bytes exactly, checked before they are split.
void decode_arrays(const std::string& a, const StateReader& r, InrCheckpoint& c) {
  const uint64_t np = r.u64("params"), ne = r.u64("ema"), nr = r.u64("rec"), nm = r.u64("motion"), nh = r.u64("holdout_params");
  const long double total = 3.0L * np + ne + nr + nm + nh;
  if (total * 4 != (long double)a.size())
    r.damaged("params", "and the other counts need " + std::to_string((unsigned long long)(total * 4)) + " bytes, arrays holds " +
                            std::to_string(a.size()));
  if (np == 0) r.damaged("params", "is 0");
  if (ne != 0 && ne != np) r.damaged("ema", "is neither 0 nor the parameters' count");
  if (nh != 0 && nh != np) r.damaged("holdout_params", "is neither 0 nor the parameters' count");
  size_t at = 0;
  auto take = [&](uint64_t count) {
    const size_t n = size_t(count);
    std::vector<float> v(n);
    std::memcpy(v.data(), a.data() + at, n * sizeof(float));
    at += n * sizeof(float);
    for (float x : v)
      if (!std::isfinite(x)) r.damaged("arrays", "hold a value that is not finite");
    return v;
  };
  InrState& st = c.state;
  st.params = take(np), st.adam.m = take(np), st.adam.v = take(np), st.ema = take(ne), c.rec = take(nr), c.motion = take(nm);
  c.holdout_params = take(nh);
}

// A fista-st run's state and arrays: every count checked against the bytes before they are split.
void decode_baseline(const std::string& a, const StateReader& r, pipeline::BaselineCheckpoint& c) {
  c.inputs_hash = r.u64("inputs_hash");
  c.tv = float(r.real("tv", 0, 1e6));
  c.window = int(r.whole("window", 0, kBig));
  c.rollbacks = int(r.whole("rollbacks", 0, kBig)), c.window_rollbacks = int(r.whole("window_rollbacks", 0, c.rollbacks));
  c.best_loss = r.real("best_loss", 0, 1e300), c.residual = r.real("residual", 0, 1e300);
  c.zero_residual = r.real("zero_residual", 0, 1e300);
  FistaState& s = c.state;
  s.k = int(r.whole("k", 0, kBig)), s.t = r.real("t", 1, 1e12), s.step_scale = float(r.real("step_scale", 1e-30, 4));
  c.seconds = r.real("seconds", 0, 1e12);
  c.history = r.history();
  const uint64_t nx = r.u64("x"), nd = r.u64("dual"), nr = r.u64("rec");
  const long double total = 3.0L * nx + nd + nr;
  if (total * 4 != (long double)a.size())
    r.damaged("x", "and the other counts need " + std::to_string((unsigned long long)(total * 4)) + " bytes, arrays holds " +
                       std::to_string(a.size()));
  size_t at = 0;
  auto take = [&](uint64_t count) {
    std::vector<float> v(static_cast<size_t>(count));
    std::memcpy(v.data(), a.data() + at, v.size() * sizeof(float));
    at += v.size() * sizeof(float);
    for (float x : v)
      if (!std::isfinite(x)) r.damaged("arrays", "hold a value that is not finite");
    return v;
  };
  s.x = take(nx), s.x_prev = take(nx), s.z = take(nx), s.dual = take(nd), c.rec = take(nr);
}

}  // namespace

CheckpointRecord decode_checkpoint(const std::string& bytes, const std::string& path) {
  std::map<std::string, std::string> sec = read_sections(bytes, path);
  const StateReader r(sec["state"], path);
  CheckpointRecord record;
  decode_options(sec["options"], sec["caller"], r, record);
  if (r.has("kind")) {
    if (r.text("kind") != "fista-st") r.damaged("kind", "names no state stinr writes");
    if (record.options.method != "fista-st" && record.options.method != "inr") r.damaged("kind", "is not of the options' method");
    decode_baseline(sec["arrays"], r, record.baseline.emplace());
    return record;
  }
  if (record.options.method != "inr") r.damaged("options", "names a method whose state is not here");
  InrCheckpoint& c = record.state;
  c.inputs_hash = r.u64("inputs_hash");
  c.window_f0 = int(r.whole("window_f0", 0, kBig)), c.steps_done = int(r.whole("steps_done", 0, kBig));
  c.rollbacks = int(r.whole("rollbacks", 0, kBig)), c.window_rollbacks = int(r.whole("window_rollbacks", 0, c.rollbacks));
  c.window_steps = r.ints("window_steps", kBig), c.frame_residuals = r.reals("frame_residuals", 1e300);
  c.best_loss = r.real("best_loss", 0, 1e300, true);
  c.output_scale = float(r.real("output_scale", 1e-30, 1e30));
  InrState& st = c.state;
  st.k = int(r.whole("k", 0, kBig));
  c.plateau_best = r.real("plateau_best", 0, 1e300, true), c.plateau_step = int(r.whole("plateau_step", 0, st.k));
  c.holdout_best = r.real("holdout_best", 0, 1e300, true), c.holdout_step = int(r.whole("holdout_step", 0, st.k));
  st.shuffle_state = r.u64("shuffle_state"), st.order_pos = r.u64("order_pos");
  st.lr_scale = float(r.real("lr_scale", 1e-30, 1));
  st.order = r.ints("order", kBig), st.last_batch = r.ints("last_batch", kBig);
  if (st.order_pos > st.order.size()) r.damaged("order_pos", "is past the frame order");
  for (int x : st.last_batch)
    if (x >= int(std::max<size_t>(st.order.size(), 1))) r.damaged("last_batch", "names a frame past the order");
  c.seconds = r.real("seconds", 0, 1e12);
  c.history = r.history();
  decode_arrays(sec["arrays"], r, c);
  return record;
}

void write_checkpoint_file(const std::string& path, const CheckpointRecord& r) { write_file_durably(path, encode_checkpoint(r)); }

CheckpointRecord read_checkpoint_file(const std::string& path) {
  return decode_checkpoint(read_text(path, kMaxCheckpointBytes), path);
}

bool is_checkpoint_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char head[32] = {};
  const size_t n = std::fread(head, 1, std::strlen(kMagic), f);
  std::fclose(f);
  return n == std::strlen(kMagic) && std::memcmp(head, kMagic, n) == 0;
}

uint64_t hash_videos(const std::vector<const Video*>& videos) {
  uint64_t h = 1469598103934665603ull;
  for (const Video* v : videos) {
    if (!v) continue;
    for (int d : {v->shape.frames, v->shape.channels, v->shape.height, v->shape.width})
      for (int k = 0; k < 4; ++k) h = (h ^ uint8_t(uint32_t(d) >> (8 * k))) * 1099511628211ull;
    const auto* b = reinterpret_cast<const uint8_t*>(v->data.data());
    for (size_t i = 0; i < v->data.size() * sizeof(float); ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  return h;
}

}  // namespace stinr::run
