#include "quality/scene_bench.hpp"

#include <algorithm>
#include <chrono>
#include <tuple>
#include <cmath>

#include "core/error.hpp"
#include "core/preprocess.hpp"
#include "sim/noise.hpp"
#include "sim/optics.hpp"
#include "sim/procedural.hpp"
#include "sim/simulate.hpp"

namespace stinr::quality {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The centre H x W of a PSF, scaled to sum 1.
Video centre_crop(const Video& p, int H, int W) {
  Video out(Shape{1, p.shape.channels, H, W});
  const int y0 = (p.shape.height - H) / 2, x0 = (p.shape.width - W) / 2;
  for (int c = 0; c < p.shape.channels; ++c) {
    double sum = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) sum += out.at(0, c, y, x) = p.at(0, c, y0 + y, x0 + x);
    if (sum > 0)
      for (size_t i = 0; i < out.shape.plane(); ++i) out.plane(0, c)[i] = float(out.plane(0, c)[i] / sum);
  }
  return out;
}

}  // namespace

CaseData make_case(Backend& be, const BenchCase& c, const Video& real_psf) {
  CaseData d;
  d.c = c;
  const ProceduralScene s = procedural_scene({c.klass, c.frames, c.channels, c.height, c.width, c.seed});
  d.description = s.description;
  d.truth_motion = s.motion;
  Video psf;
  const int factor = real_psf_factor(c.psf);
  if (factor == 0) {
    psf = microlens_psf(c.height, c.width, c.channels, c.seed);
  } else {
    if (real_psf.data.empty())
      bad_input("case " + c.id + " needs the real DiffuserCam PSF (../shared/data/diffusercam/psf_sample.tif, or --real-psf)");
    const Video ds = downsample(real_psf, factor, "the real PSF");
    if (ds.shape.height < c.height || ds.shape.width < c.width)
      bad_input("case " + c.id + ": the real PSF downsampled by " + std::to_string(factor) + " is " +
                std::to_string(ds.shape.height) + "x" + std::to_string(ds.shape.width) + ", smaller than the case's " +
                std::to_string(c.height) + "x" + std::to_string(c.width));
    psf = centre_crop(ds, c.height, c.width);
  }
  SensorModel sensor;
  sensor.photons = c.photons;
  Simulation sim = simulate(be, s.frames, psf, sensor, c.seed + 1);
  d.truth = std::move(sim.truth);
  d.psf = std::move(sim.psf);
  d.meas = std::move(sim.sensor.counts);
  return d;
}

Sweep tv_sweep(Backend& be, const CaseData& d, const std::string& method, const pipeline::Observer& obs) {
  Sweep s;
  auto run = [&](int k) {
    pipeline::Options o;
    o.method = method;
    o.history = false;
    o.fista.tv = float(1e-4 * std::pow(10.0, 0.5 * k));
    const auto t0 = std::chrono::steady_clock::now();
    pipeline::Result r = pipeline::reconstruct(be, d.psf, d.meas, o, obs);
    MethodScore m;
    m.method = m.solver = method;
    m.tv = *o.fista.tv;
    m.seconds = since(t0);
    m.q = quality_of(d.truth, r.frames);
    if (s.runs.empty() || m.q.psnr > s.runs[s.best].q.psnr) s.best = s.runs.size(), s.best_frames = std::move(r.frames);
    s.runs.push_back(m);
    return m.q.psnr;
  };
  int lo = -1, hi = 5;
  for (int k = lo; k <= hi; ++k) run(k);
  // Past an end of the grid while that end is the best, up to three more half-decades each way.
  auto best_k = [&] { return int(std::lround(2 * std::log10(double(s.runs[s.best].tv) / 1e-4))); };
  while (best_k() == lo && lo > -4) run(--lo);
  while (best_k() == hi && hi < 8) run(++hi);
  return s;
}

namespace {
// The grid's pieces: one run, and one line along lambda (its best PSNR).
struct StGrid {
  Backend& be;
  const CaseData& d;
  float centre;
  const pipeline::Observer& obs;
  Sweep s;
  double run(float mu, bool joint, int k) {
    pipeline::Options o;
    o.method = "fista-st";
    o.history = false;
    o.fista.tv = float(centre * std::pow(10.0, 0.5 * k));
    o.fista.tv_time = mu;
    o.fista.tv_time_norm = joint ? "joint" : "split";
    const auto t0 = std::chrono::steady_clock::now();
    pipeline::Result r = pipeline::reconstruct(be, d.psf, d.meas, o, obs);
    MethodScore m;
    m.method = m.solver = "fista-st";
    m.tv = *o.fista.tv, m.tv_time = mu, m.joint = joint;
    m.seconds = since(t0);
    m.q = quality_of(d.truth, r.frames);
    if (s.runs.empty() || m.q.psnr > s.runs[s.best].q.psnr) s.best = s.runs.size(), s.best_frames = std::move(r.frames);
    s.runs.push_back(m);
    return m.q.psnr;
  }
  double line(float mu, bool joint) {
    std::vector<double> psnr;  // at k = lo..hi
    int lo = -1, hi = 1;
    for (int k = lo; k <= hi; ++k) psnr.push_back(run(mu, joint, k));
    while (psnr.front() >= *std::max_element(psnr.begin(), psnr.end()) && lo > -4) psnr.insert(psnr.begin(), run(mu, joint, --lo));
    while (psnr.back() >= *std::max_element(psnr.begin(), psnr.end()) && hi < 4) psnr.push_back(run(mu, joint, ++hi));
    return *std::max_element(psnr.begin(), psnr.end());
  }
};
}  // namespace

Sweep st_lines(Backend& be, const CaseData& d, float centre, const std::vector<float>& mu, const pipeline::Observer& obs) {
  StGrid g{be, d, centre, obs, {}};
  for (float m : mu) g.line(m, true);
  return std::move(g.s);
}

Sweep st_grid(Backend& be, const CaseData& d, float centre, bool split, const pipeline::Observer& obs) {
  StGrid g{be, d, centre, obs, {}};
  std::vector<double> best;  // per joint line, in kStGridMu's order
  for (float mu : kStGridMu) best.push_back(g.line(mu, true));
  const double top = *std::max_element(best.begin(), best.end());
  // Past an end of the temporal weights while that end is the best of all.
  for (auto [mu, b, factor] : {std::tuple{kStGridMu.front(), best.front(), 0.5f}, std::tuple{kStGridMu.back(), best.back(), 2.f}}) {
    while (b >= top && mu * factor >= 1.f / 16 && mu * factor <= 16) {
      mu *= factor;
      const double p = g.line(mu, true);
      if (p < b) break;
      b = p;
    }
  }
  if (split)
    for (float mu : kStGridSplitMu) g.line(mu, false);
  return std::move(g.s);
}

DefaultRun run_default(Backend& be, const CaseData& d, const pipeline::InrOptions& inr, const pipeline::Observer& obs) {
  pipeline::Options o;
  o.method = "inr";
  o.inr = inr;
  return run_variant(be, d, o, obs);
}

DefaultRun run_variant(Backend& be, const CaseData& d, pipeline::Options o, const pipeline::Observer& obs) {
  o.history = false;
  const auto t0 = std::chrono::steady_clock::now();
  DefaultRun r;
  r.result = pipeline::reconstruct(be, d.psf, d.meas, o, obs);
  r.score.seconds = since(t0);
  r.score.method = "default";
  r.score.solver = r.result.solver;
  r.score.tv = r.result.tv;
  r.score.tv_time = r.result.tv_time, r.score.joint = r.result.tv_time_joint;
  r.score.q = quality_of(d.truth, r.result.frames);
  if (r.result.inr) r.at_ceiling = r.result.inr->ceiling_fraction;
  if (!r.result.motion.data.empty())
    r.motion = motion_quality(r.result.motion, d.truth_motion, d.truth);
  return r;
}

Json case_json(const CaseData& d) {
  const BenchCase& c = d.c;
  Json j = Json::object();
  j.set("id", c.id).set("split", c.split).set("class", c.klass).set("psf", c.psf).set("photons", c.photons);
  j.set("frames", c.frames).set("channels", c.channels).set("height", c.height).set("width", c.width);
  j.set("seed", double(c.seed)).set("standard", c.standard()).set("scene", d.description);
  return j;
}

Json score_json(const MethodScore& s) {
  Json j = Json::object();
  j.set("method", s.method).set("solver", s.solver).set("tv", double(s.tv)).set("seconds", s.seconds);
  if (s.tv_time) j.set("tv_time", double(*s.tv_time)).set("tv_time_norm", s.joint ? "joint" : "split");
  j.set("psnr", s.q.psnr).set("ssim", s.q.ssim).set("psnr_still", s.q.psnr_still).set("psnr_moving", s.q.psnr_moving);
  j.set("still_px", s.q.still_px).set("moving_px", s.q.moving_px);
  return j;
}

Json sweep_json(const Sweep& s) {
  Json j = Json::object(), runs = Json::array();
  for (const MethodScore& m : s.runs) runs.push(score_json(m));
  j.set("best", score_json(s.runs[s.best])).set("runs", runs);
  return j;
}

Json default_json(const DefaultRun& r) {
  Json j = score_json(r.score);
  const pipeline::Result& res = r.result;
  if (res.plan) {
    Json p = Json::object();
    p.set("solver", res.plan->solver).set("photons", res.plan->noise.photons).set("thirds", res.plan->noise.motion_ratio);
    p.set("pair", res.plan->noise.pair_ratio).set("tv", double(res.plan->tv)).set("enc_max_freq", res.plan->enc_max_freq);
    p.set("thirds_z", res.plan->noise.motion_z).set("pair_z", res.plan->noise.pair_z);
    j.set("plan", p);
  }
  if (res.inr) {
    j.set("steps", res.inr->steps).set("held_out_step", res.inr->held_out_step).set("parameters", double(res.inr->parameters));
    j.set("at_ceiling", r.at_ceiling).set("output_scale", double(res.inr->config.output_scale));
  }
  if (r.motion) {
    const MotionQuality& m = *r.motion;
    Json mj = Json::object();
    mj.set("epe_moving", m.epe_moving).set("zero_moving", m.zero_moving).set("epe_still", m.epe_still);
    mj.set("epe_object", m.epe_object).set("zero_object", m.zero_object).set("moving_px", m.moving_px).set("still_px", m.still_px);
    mj.set("accel", m.accel).set("accel_true", m.accel_true).set("tracks", m.tracks);
    j.set("motion", mj);
  }
  return j;
}

}  // namespace stinr::quality
