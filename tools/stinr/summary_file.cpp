#include "summary_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"
#include "exact_json.hpp"
#include "io/image_io.hpp"
#include "io/sealed_json.hpp"
#include "run/checkpoint_file.hpp"

namespace stinr::cli {
namespace {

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
                             {"motion_z", p.noise.motion_z}, {"pair_z", p.noise.pair_z}, {"st_tv", p.st.tv},
                             {"st_tv_time", p.st.tv_time}})
    j.set(k, hex_float(v));
  j.set("warm_start_solver", p.warm_start_solver);
  Json r = Json::array(), ir = Json::array();
  for (const auto& x : p.reasons) r.push(x);
  for (const auto& x : p.inr_reasons) ir.push(x);
  return j.set("reasons", r).set("inr_reasons", ir);
}

Plan read_plan(const ExactFields& r, const Json& j, const Shape& video) {
  Plan p;
  p.solver = j["solver"].str(), p.motion = j["motion"].boolean();
  if (p.solver != "inr" && p.solver != "fista" && p.solver != "fista-st" && p.solver != "fista-avg")
    r.bad("plan.solver", "names no solver");
  p.warm_start_solver = r.at(j, "warm_start_solver").str();
  if (p.warm_start_solver != "fista" && p.warm_start_solver != "fista-st") r.bad("plan.warm_start_solver", "names no solver");
  // Every number in the range the plan gives it (the seal tells an edit; these, a defect): a
  // weight finite, >= 0 and within float32, a size or count a run can have.
  auto weight = [&](const char* k) { return float(r.exact_in(j, k, 0, 1e30, "a finite weight >= 0")); };
  auto finite = [&](const char* k) { return r.exact_in(j, k, -1e30, 1e30, "a finite value"); };
  p.st.tv = weight("st_tv"), p.st.tv_time = weight("st_tv_time");
  p.tv = weight("tv"), p.channels = r.exact_whole(j, "channels", 1, 3), p.window = r.exact_whole(j, "window", 1, video.frames);
  p.overlap = r.exact_whole(j, "overlap", 0, p.window / 2), p.enc_max_freq = r.exact_whole(j, "enc_max_freq", 1, 1 << 23);
  p.object_depth = r.exact_whole(j, "object_depth", 1, 64), p.object_width = r.exact_whole(j, "object_width", 1, 4096);
  p.motion_depth = r.exact_whole(j, "motion_depth", 1, 64), p.motion_width = r.exact_whole(j, "motion_width", 1, 4096);
  p.max_steps = r.exact_whole(j, "max_steps", 1, 1e7), p.warm_start_steps = r.exact_whole(j, "warm_start_steps", 0, 1e7);
  p.warm_start_tv = weight("warm_start_tv"), p.tv_frame = weight("tv_frame");
  p.inr_tv = weight("inr_tv"), p.motion_prior = weight("motion_prior");
  p.motion_tv = weight("motion_tv"), p.motion_gate = weight("motion_gate");
  p.holdout = r.exact_in(j, "holdout", 0, 0.5, "a fraction in [0, 0.5]");
  p.frames_per_step = r.exact_whole(j, "frames_per_step", 1, std::max(1, video.frames));
  p.saturated = long(r.exact_whole(j, "saturated", 0, std::min(2e9, double(video.frames) * video.channels * video.height * video.width)));
  NoiseStats& n = p.noise;
  n.gain = r.exact_in(j, "gain", 0, 1e30, "a gain >= 0"), n.gain_spatial = r.exact_in(j, "gain_spatial", 0, 1e30, "a gain >= 0");
  n.gain_temporal = r.exact_in(j, "gain_temporal", 0, 1e30, "a gain >= 0");
  n.photons = r.exact_in(j, "photons", 0, 1e30, "a photon count >= 0");
  n.pair_ratio = finite("pair_ratio"), n.motion_ratio = finite("motion_ratio");
  n.motion_z = finite("motion_z"), n.pair_z = finite("pair_z");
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
    j.set(k, hex_float(x));
  j.set("plan", v.plan ? plan_exact(*v.plan) : Json()).set("inputs", f.inputs);
  Json sums = Json::array();
  for (uint64_t h : f.frame_checksums) {
    char b[24];
    std::snprintf(b, sizeof b, "%016llx", (unsigned long long)h);
    sums.push(std::string(b));
  }
  j.set("frame_checksums", sums).set("options", f.options);
  return sealed_dump(j);
}

SummaryFile read_summary(const std::string& path) {
  const std::string text = read_text(path, size_t(16) << 20);
  if (text.find("\"stinr reconstruct --check-only --summary-out\"") == std::string::npos)
    bad_input(path + ": not a video summary (reconstruct --check-only --summary-out writes one)");
  const Json j = parse_sealed(text, path);
  const ExactFields r(path);
  if (!j.has("made_by") || j["made_by"].str() != "stinr reconstruct --check-only --summary-out")
    bad_input(path + ": not a video summary (reconstruct --check-only --summary-out writes one)");
  SummaryFile f;
  pipeline::VideoSummary& v = f.summary;
  v.shape = Shape{r.exact_whole(j, "frames", 1, 1e9), r.exact_whole(j, "channels", 1, 3), r.exact_whole(j, "height", 1, 1e5), r.exact_whole(j, "width", 1, 1e5)};
  // Every value in the range reconstruct gives it (the seal tells an edit; these, a defect).
  v.ymax = float(r.exact_in(j, "ymax", 1e-30, 1e30, "a positive scale"));
  v.noise_floor = r.exact_in(j, "noise_floor", 0, 1e300, "a loss >= 0");
  v.zero_residual = r.exact_in(j, "zero_residual", 0, 1e300, "a residual >= 0");
  v.saturated = long(r.exact_in(j, "saturated", 0, double(v.shape.frames) * v.shape.channels * v.shape.height * v.shape.width,
                                "a count of the video's values"));
  if (double(v.saturated) != r.exact(j, "saturated")) r.bad("saturated", "is not a whole count");
  v.holdout = r.exact_in(j, "holdout", 0, 0.5, "a fraction in [0, 0.5]");
  v.window = r.exact_whole(j, "window", 1, v.shape.frames), v.overlap = r.exact_whole(j, "overlap", 0, v.window / 2);
  if (!(v.ymax > 0)) r.bad("ymax", "is not positive");
  if (j.has("plan") && !j["plan"].is_null()) v.plan = read_plan(ExactFields(path + ": plan"), j["plan"], v.shape);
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
