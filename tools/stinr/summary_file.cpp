#include "summary_file.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "run/checkpoint_file.hpp"

namespace stinr::cli {
namespace {

std::string hex(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

// The plan's every field, exactly.
Json plan_exact(const Plan& p) {
  Json j = Json::object();
  j.set("solver", p.solver).set("motion", p.motion);
  for (const auto& [k, v] : {std::pair<const char*, double>{"tv", p.tv}, {"channels", p.channels}, {"window", p.window},
                             {"overlap", p.overlap}, {"enc_max_freq", p.enc_max_freq}, {"object_depth", p.object_depth},
                             {"object_width", p.object_width}, {"motion_depth", p.motion_depth}, {"motion_width", p.motion_width},
                             {"max_steps", p.max_steps}, {"warm_start_steps", p.warm_start_steps}, {"warm_start_tv", p.warm_start_tv},
                             {"tv_frame", p.tv_frame}, {"inr_tv", p.inr_tv}, {"motion_prior", p.motion_prior},
                             {"motion_tv", p.motion_tv}, {"motion_gate", p.motion_gate}, {"holdout", p.holdout},
                             {"frames_per_step", p.frames_per_step}, {"saturated", double(p.saturated)},
                             {"gain", p.noise.gain}, {"gain_spatial", p.noise.gain_spatial},
                             {"gain_temporal", p.noise.gain_temporal}, {"photons", p.noise.photons},
                             {"pair_ratio", p.noise.pair_ratio}, {"motion_ratio", p.noise.motion_ratio},
                             {"motion_z", p.noise.motion_z}, {"pair_z", p.noise.pair_z}})
    j.set(k, hex(v));
  Json r = Json::array(), ir = Json::array();
  for (const auto& x : p.reasons) r.push(x);
  for (const auto& x : p.inr_reasons) ir.push(x);
  return j.set("reasons", r).set("inr_reasons", ir);
}

class Reader {
 public:
  explicit Reader(const std::string& path) : path_(path) {}
  [[noreturn]] void bad(const std::string& key, const std::string& what) const { bad_input(path_ + ": " + key + " " + what); }
  double real(const Json& j, const std::string& key) const {
    if (!j.has(key) || j[key].type() != Json::Type::String) bad(key, "is missing");
    char* end = nullptr;
    const double x = std::strtod(j[key].str().c_str(), &end);
    if (j[key].str().empty() || *end || !std::isfinite(x)) bad(key, "is not a finite hex float");
    return x;
  }
  int whole(const Json& j, const std::string& key, double lo, double hi) const {
    const double x = real(j, key);
    if (x != std::floor(x) || x < lo || x > hi) bad(key, "is not a whole number in range");
    return int(x);
  }

 private:
  std::string path_;
};

Plan read_plan(const Reader& r, const Json& j) {
  Plan p;
  p.solver = j["solver"].str(), p.motion = j["motion"].boolean();
  if (p.solver != "inr" && p.solver != "fista" && p.solver != "fista-avg") r.bad("plan.solver", "names no solver");
  p.tv = float(r.real(j, "tv")), p.channels = r.whole(j, "channels", 1, 3), p.window = r.whole(j, "window", 1, 1e9);
  p.overlap = r.whole(j, "overlap", 0, 1e9), p.enc_max_freq = r.whole(j, "enc_max_freq", 1, 1 << 20);
  p.object_depth = r.whole(j, "object_depth", 1, 64), p.object_width = r.whole(j, "object_width", 1, 4096);
  p.motion_depth = r.whole(j, "motion_depth", 1, 64), p.motion_width = r.whole(j, "motion_width", 1, 4096);
  p.max_steps = r.whole(j, "max_steps", 1, 1e9), p.warm_start_steps = r.whole(j, "warm_start_steps", 0, 1e9);
  p.warm_start_tv = float(r.real(j, "warm_start_tv")), p.tv_frame = float(r.real(j, "tv_frame"));
  p.inr_tv = float(r.real(j, "inr_tv")), p.motion_prior = float(r.real(j, "motion_prior"));
  p.motion_tv = float(r.real(j, "motion_tv")), p.motion_gate = float(r.real(j, "motion_gate"));
  p.holdout = r.real(j, "holdout"), p.frames_per_step = r.whole(j, "frames_per_step", 1, 1e6);
  p.saturated = long(r.real(j, "saturated"));
  NoiseStats& n = p.noise;
  n.gain = r.real(j, "gain"), n.gain_spatial = r.real(j, "gain_spatial"), n.gain_temporal = r.real(j, "gain_temporal");
  n.photons = r.real(j, "photons"), n.pair_ratio = r.real(j, "pair_ratio"), n.motion_ratio = r.real(j, "motion_ratio");
  n.motion_z = r.real(j, "motion_z"), n.pair_z = r.real(j, "pair_z");
  for (const Json& x : j["reasons"].items()) p.reasons.push_back(x.str());
  for (const Json& x : j["inr_reasons"].items()) p.inr_reasons.push_back(x.str());
  return p;
}

}  // namespace

std::vector<uint64_t> frame_checksums(const Video& meas) {
  std::vector<uint64_t> h;
  for (int f = 0; f < meas.shape.frames; ++f) {
    const Video one = meas.frames(f, 1);
    h.push_back(run::hash_videos({&one}));
  }
  return h;
}

std::string summary_text(const SummaryFile& f) {
  const pipeline::VideoSummary& v = f.summary;
  Json j = Json::object();
  j.set("made_by", "stinr reconstruct --check-only --summary-out");
  for (const auto& [k, x] : {std::pair<const char*, double>{"frames", v.shape.frames}, {"channels", v.shape.channels},
                             {"height", v.shape.height}, {"width", v.shape.width}, {"ymax", v.ymax},
                             {"noise_floor", v.noise_floor}, {"zero_residual", v.zero_residual},
                             {"saturated", double(v.saturated)}, {"holdout", v.holdout}, {"window", v.window},
                             {"overlap", v.overlap}})
    j.set(k, hex(x));
  j.set("plan", v.plan ? plan_exact(*v.plan) : Json()).set("inputs", f.inputs);
  Json sums = Json::array();
  for (uint64_t h : f.frame_checksums) {
    char b[24];
    std::snprintf(b, sizeof b, "%016llx", (unsigned long long)h);
    sums.push(std::string(b));
  }
  j.set("frame_checksums", sums).set("options", f.options);
  return j.dump() + "\n";
}

SummaryFile read_summary(const std::string& path) {
  const Json j = Json::parse(read_text(path, size_t(16) << 20), path);
  const Reader r(path);
  if (!j.has("made_by") || j["made_by"].str() != "stinr reconstruct --check-only --summary-out")
    bad_input(path + ": not a video summary (reconstruct --check-only --summary-out writes one)");
  SummaryFile f;
  pipeline::VideoSummary& v = f.summary;
  v.shape = Shape{r.whole(j, "frames", 1, 1e9), r.whole(j, "channels", 1, 3), r.whole(j, "height", 1, 1e5), r.whole(j, "width", 1, 1e5)};
  v.ymax = float(r.real(j, "ymax")), v.noise_floor = r.real(j, "noise_floor"), v.zero_residual = r.real(j, "zero_residual");
  v.saturated = long(r.real(j, "saturated")), v.holdout = r.real(j, "holdout");
  v.window = r.whole(j, "window", 1, v.shape.frames), v.overlap = r.whole(j, "overlap", 0, v.window / 2);
  if (!(v.ymax > 0)) r.bad("ymax", "is not positive");
  if (j.has("plan") && !j["plan"].is_null()) v.plan = read_plan(r, j["plan"]);
  if (!j.has("inputs") || j["inputs"].type() != Json::Type::Object) r.bad("inputs", "is missing");
  f.inputs = j["inputs"];
  for (const Json& h : j["frame_checksums"].items()) {
    char* end = nullptr;
    const unsigned long long x = std::strtoull(h.str().c_str(), &end, 16);
    if (h.str().size() != 16 || *end) r.bad("frame_checksums", "holds a value that is not 16 hex digits");
    f.frame_checksums.push_back(uint64_t(x));
  }
  if (int(f.frame_checksums.size()) != v.shape.frames) r.bad("frame_checksums", "are not one per frame");
  if (!j.has("options") || j["options"].type() != Json::Type::Object) r.bad("options", "is missing");
  f.options = j["options"];
  return f;
}

}  // namespace stinr::cli
