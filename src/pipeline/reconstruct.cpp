#include "pipeline/reconstruct.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/settings.hpp"
#include "pipeline/option_table.hpp"
#include "pipeline/result_check.hpp"
#include "pipeline/space_time.hpp"
#include "pipeline/tv_choice.hpp"

namespace stinr::pipeline {
namespace {

// The PSF checked against the measurements, each channel scaled to sum 1; a mono PSF is used for
// every channel of colour measurements.
Video normalised_psf(const Video& psf, const Shape& m) {
  const Shape& p = psf.shape;
  if (p.frames != 1) bad_setting("psf", p.str(), "a PSF must be a single image");
  if (p.height != m.height || p.width != m.width)
    bad_setting("psf", p.str(), "its height and width must be the measurements' (" + m.str() + ")");
  if (p.channels != 1 && p.channels != m.channels)
    bad_setting("psf", p.str(), "give a mono PSF or one channel per measurement channel (" + std::to_string(m.channels) + ")");
  Video out(Shape{1, m.channels, p.height, p.width});
  for (int c = 0; c < m.channels; ++c) {
    const float* src = psf.plane(0, p.channels == 1 ? 0 : c);
    double sum = 0;
    for (size_t i = 0; i < p.plane(); ++i) {
      if (!std::isfinite(src[i]) || src[i] < 0)
        bad_setting("psf", p.str(), "holds a negative or non-finite value (" + num(src[i]) + ") in channel " + std::to_string(c));
      sum += src[i];
    }
    if (!(sum > 0)) bad_setting("psf", p.str(), "channel " + std::to_string(c) + " is all zero");
    float* dst = out.plane(0, c);
    for (size_t i = 0; i < p.plane(); ++i) dst[i] = float(src[i] / sum);
  }
  return out;
}

// The measurement weights: the measurements' shape, each in [0, 1], some in the loss (SettingError).
void check_weights(const Video& weights, const Shape& s) {
  if (weights.data.empty()) return;
  if (!(weights.shape == s)) bad_setting("weights", weights.shape.str(), "must have the measurements' shape " + s.str());
  size_t in_loss = 0;
  for (float w : weights.data) {
    if (!(w >= 0.f && w <= 1.f)) bad_setting("weights", num(double(w)), "every weight must be in [0, 1] (0: left out, 1: kept)");
    in_loss += w > 0.f;
  }
  if (in_loss == 0)
    bad_setting("weights", "of " + s.str(), "every measurement value has weight 0 (saturated values get 0): nothing is left to fit");
}

// A shard whose plan chose a baseline: refused (SettingError "shard").
[[noreturn]] void refuse_sharded(const Options::Shard& shard, const std::string& solver) {
  bad_setting("shard", std::to_string(shard.index) + "/" + std::to_string(shard.count),
              "the plan chose " + solver + " for these frames, and only the INR is sharded: run without --shard (" + solver +
                  " is fast), or give --motion on for the INR");
}

// The INR loss's noise floor: Poisson variance g x mean per value, g in the scaled measurements'
// units (0 without a plan).
double noise_floor_of(const Plan* plan, const Video& scaled, float ymax) {
  if (!plan) return 0;
  double mean = 0;
  for (float v : scaled.data) mean += std::max(double(v), 0.0);
  return plan->noise.gain / ymax * mean / double(std::max<size_t>(1, scaled.data.size()));
}

// A joined INR result into r (frames in the scaled measurements' unit): checked, its motion
// chained to frame 0 of the whole video. r.zero_residual is set.
void finish_inr(InrResult ir, const Shape& s, Result& r) {
  r.frames = ir.rec;
  r.iterations = ir.steps / std::max(1, ir.windows);
  r.batches = ir.windows;
  r.window = ir.window;
  r.residual = ir.residual;
  r.rollbacks = ir.rollbacks;
  r.loss = ir.history;
  check_result("inr", r.frames, r.residual, r.zero_residual);
  check_trajectories(ir);
  if (ir.config.motion) r.motion = reference_to_first(ir.spans, ir.parts, s);
  r.inr = std::move(ir);
}

// The INR on the scaled measurements (its noise floor from the plan), into r.
void reconstruct_inr(Backend& be, const Video& psf, const Video& meas, float ymax, const InrOptions& inr_opts, const Options& o,
                     const Observer& obs, Result& r) {
  const VideoSummary* v = o.summary;
  const Shape s = v ? v->shape : meas.shape;  // the whole video's
  InrSpec spec = inr_spec(be, psf, meas, inr_opts, r.plan ? &*r.plan : nullptr, o.weights, obs, o.shard.index, o.shard.count, v);
  spec.noise_floor = v ? v->noise_floor : noise_floor_of(r.plan ? &*r.plan : nullptr, meas, ymax);
  spec.history = o.history;
  spec.truth = o.truth;
  r.noise_floor = spec.noise_floor, r.holdout = spec.holdout;
  r.window = spec.window > 0 ? std::min(spec.window, s.frames) : s.frames;
  InrResult ir = run_inr(be, psf, meas, spec, o.inr_hooks, obs);
  r.seconds = ir.seconds;
  r.zero_residual = v ? v->zero_residual : zero_residual(meas);
  if (o.shard.count > 0) {  // a shard's windows, unjoined (join_shards)
    for (const WindowOutput& p : ir.parts)
      for (float v : p.rec.data)
        if (!std::isfinite(v))
          throw Error(ErrorKind::Numerics, "inr: window " + std::to_string(p.index) + " holds a non-finite value; nothing was written");
    r.iterations = ir.steps / std::max(1, ir.windows);
    r.batches = ir.windows, r.rollbacks = ir.rollbacks, r.loss = ir.history;
    r.inr = std::move(ir);
    return;
  }
  finish_inr(std::move(ir), s, r);
}

// The untrained network frame by frame, into r.
void reconstruct_udn(Backend& be, const Video& psf, const Video& meas, const Video& meas_in, float ymax, const Options& o,
                     const Observer& obs, Result& r) {
  UdnSpec spec;
  spec.cfg = udn_config(o.udn);
  spec.cfg.output_scale = 0;  // from the data
  if (spec.cfg.noise_stop) spec.noise_gain = measure_noise(meas_in).gain / ymax;  // in the scaled measurements' units
  spec.history = o.history;
  spec.truth = o.truth;
  spec.weights = o.weights;  // saturated values left out of the loss
  BaselineResult b = run_udn(be, psf, meas, spec, obs);
  r.frames = std::move(b.rec);
  r.seconds = b.seconds;
  r.iterations = b.iterations;
  r.batches = b.batches;
  r.window = 1;
  r.residual = b.residual;
  r.zero_residual = b.zero_residual;
  r.rollbacks = b.rollbacks;
  r.udn = spec.cfg;
  r.loss = std::move(b.history);
  check_result("udn", r.frames, r.residual, r.zero_residual);
}

// A frame-by-frame baseline (or the plan's choice under the INR's auto preset), into r.
void reconstruct_baseline(Backend& be, const Video& psf, const Video& meas, const Options& o, const Observer& obs, Result& r) {
  const Shape& s = meas.shape;
  const bool inr = o.method == "inr";
  BaselineSpec spec;
  if (inr && r.solver == "fista-st") {  // the plan's space-time solver over the plan's windows
    FistaOptions f;
    f.iters = o.inr.iters;
    f.tv = o.inr.tv;
    f.window = o.inr.window.value_or(r.plan->window);
    f.overlap = o.inr.overlap.value_or(r.plan->overlap);
    spec = fista_st_spec(be, psf, meas, f, r.plan->noise, o.weights, o.inr.seed.value_or(1), o.baseline_hooks.resume, obs);
  } else if (inr) {  // the plan's frame-by-frame solver, its weight by validation (unless given)
    FistaOptions f;
    f.iters = o.inr.iters;
    f.tv = o.inr.tv;
    if (!f.tv) {
      const int n = std::min(s.frames, kTvChoiceFrames);  // a long video's first frames tell
      const int iters = std::min(f.iters.value_or(kDefaultIters), kTvChoiceMaxIters);
      f.tv = choose_tv(be, psf, meas.frames(0, n), r.solver, r.plan->tv, iters,
                       o.weights.data.empty() ? Video() : o.weights.frames(0, n), o.inr.seed.value_or(1), obs).tv;
    }
    f.window = r.solver == "fista-avg" ? 0 : o.inr.window.value_or(r.plan->window);
    spec = baseline_spec(r.solver, f);
  } else if (o.method == "admm") {
    spec = baseline_spec(o.admm);
    if (!o.admm.tv) {  // FISTA's rule for one frame's photons, converted per batch
      const double photons = measure_noise(meas).photons;
      spec.admm_tv_fista_units = fista_tv_rule(photons);
      obs.note("admm: TV weight from the noise, about " + num(photons, 3) + " photons at the brightest pixel of each frame: "
               "FISTA's rule (" + num(*spec.admm_tv_fista_units, 3) + ") in ADMM's units x " + num(kAdmmRuleFactor) +
               " (the plan's rule; --tv sets tau)");
    }
  } else if (o.method == "wiener") {
    spec = baseline_spec(o.wiener);
    if (!o.wiener.lambda) {
      const double photons = measure_noise(meas).photons;
      spec.lambda = wiener_lambda_rule(photons);
      obs.note("wiener: lambda " + num(spec.lambda, 3) + " from the noise, about " + num(photons, 3) +
               " photons at the brightest pixel of each frame (the plan's rule; --lambda sets it)");
    }
  } else if (o.method == "fista-st") {
    spec = fista_st_spec(be, psf, meas, o.fista, measure_noise(meas), o.weights, 1, o.baseline_hooks.resume, obs);
  } else {
    spec = baseline_spec(o.method, o.fista);
    if (!o.fista.tv) {  // the plan's rule for the photons each reconstructed image holds
      const int per_image = o.method == "fista-avg" ? (spec.window > 0 ? std::min(spec.window, s.frames) : s.frames) : 1;
      const double photons = measure_noise(meas).photons * per_image;
      spec.tv = fista_tv_rule(photons);
      obs.note(o.method + ": TV weight " + num(spec.tv, 3) + " from the noise, about " + num(photons, 3) + " photons at the brightest "
               "pixel of each image it reconstructs (the plan's rule; --tv sets it)");
    }
  }
  spec.weights = o.weights;
  spec.history = o.history;
  spec.truth = o.truth;
  r.window = spec.window > 0 ? std::min(spec.window, s.frames) : s.frames;
  BaselineResult b = run_baseline(be, psf, meas, spec, obs, {}, o.baseline_hooks);
  r.frames = std::move(b.rec);
  r.seconds = b.seconds;
  r.iterations = b.iterations;
  r.batches = b.batches;
  r.residual = b.residual;
  r.zero_residual = b.zero_residual;
  r.rollbacks = b.rollbacks;
  r.tv = b.tv, r.lambda = b.lambda, r.mu1 = spec.mu1, r.mu2 = spec.mu2, r.mu3 = spec.mu3;
  if (spec.method == "fista-st") r.tv_time = spec.tv_time, r.tv_time_joint = spec.tv_time_joint, r.overlap = b.overlap;
  r.loss = std::move(b.history);
  check_result(o.method, r.frames, r.residual, r.zero_residual);
}

}  // namespace

const std::vector<std::string>& methods() {
  static const std::vector<std::string> m = {"fista", "fista-avg", "fista-st", "admm", "wiener", "udn", "inr"};
  return m;
}

void check_options(const Options& o, int frames) {
  const auto& m = methods();
  if (std::find(m.begin(), m.end(), o.method) == m.end())
    bad_setting("method", "'" + o.method + "'", "expected fista, fista-avg, fista-st, admm, wiener, udn or inr");
  check_option_ranges(o);
  if (o.method == "fista" || o.method == "fista-avg" || o.method == "fista-st") baseline_spec(o.method, o.fista);
  else if (o.method == "admm") baseline_spec(o.admm);
  else if (o.method == "wiener") baseline_spec(o.wiener);
  else if (o.method == "udn") udn_config(o.udn);
  else check_inr_options(o.inr, frames > 0 ? frames : 1000000);
  if (o.shard.count > 0 && o.method != "inr")
    bad_setting("shard", std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count), "only the INR is sharded (--method inr)");
  if (o.shard.count > 0 && (o.shard.index < 0 || o.shard.index >= o.shard.count))
    bad_setting("shard", std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count),
                "expected K/N with 0 <= K < N (K counts from 0, as Slurm's array task ids do)");
}

Result reconstruct(Backend& be, const Video& psf_in, const Video& meas_in, const Options& o, const Observer& obs) {
  const Shape& s = meas_in.shape;
  check_options(o, o.summary ? o.summary->shape.frames : s.frames);
  if (s.count() == 0) bad_setting("meas", s.str(), "no measurements");
  for (float v : meas_in.data)
    if (!std::isfinite(v)) bad_setting("meas", s.str(), "holds a non-finite value");
  check_weights(o.weights, s);
  if (!o.truth.data.empty() && !(o.truth.shape == s))
    bad_setting("truth", o.truth.shape.str(), "must have the measurements' shape " + s.str());
  const Video psf = normalised_psf(psf_in, s);

  Result r;
  r.method = o.method;
  r.solver = o.method;
  for (float w : o.weights.data) r.saturated += w == 0.f;
  const bool inr = o.method == "inr";
  const std::string preset = o.inr.preset.value_or("auto");
  const VideoSummary* v = o.summary;
  if (v && (!inr || o.shard.count == 0 || !(v->shape.channels == s.channels && v->shape.height == s.height &&
                                            v->shape.width == s.width) || ((preset == "auto" || preset == "fast") && !v->plan)))
    bad_setting("summary", v->shape.str(), "is for a shard of the INR over frames of " + s.str() + "'s size, with its plan");
  if (v) r.saturated = v->saturated;
  if (inr && preset == "auto") {  // the model from the data (stinr plan), on the measurements as given
    r.plan = v ? *v->plan : make_plan(meas_in, r.saturated);
    for (const auto& why : r.plan->reasons) obs.note("plan: " + why);
    if (!o.inr.motion) r.solver = r.plan->solver;  // motion given: the INR, as asked
    else if (r.plan->solver != "inr")
      for (const auto& why : r.plan->inr_reasons) obs.note("plan: " + why + " (motion " + (*o.inr.motion ? "on" : "off") + " asked for)");
    if (r.solver != "inr" && o.shard.count > 0) refuse_sharded(o.shard, r.solver);
    if (r.solver != "inr")
      obs.note("plan: reconstructing with " + r.solver +
               (r.solver == "fista-avg"  ? " (one object from the mean of all frames)"
                : r.solver == "fista-st" ? " (the frames of each window jointly, space-time TV)"
                                         : " (frame by frame)") +
               "; setting motion on or off runs the INR instead");
  }
  // The fast preset's grid follows the noise level: the plan's highest frequency, in cells.
  InrOptions inr_opts = o.inr;
  if (inr && preset == "fast" && !o.inr.object_grid) {
    std::string why;
    inr_opts = with_noise_grid(o.inr, v ? *v->plan : make_plan(meas_in, r.saturated), v ? v->shape.frames : s.frames, &why);
    obs.note(why);
  }
  // One scale for the whole video: measurements to a maximum of 1.
  const float ymax = v ? v->ymax : max_value(meas_in);
  if (!(ymax > 0)) bad_setting("meas", s.str(), "the measurements are all zero (after background subtraction?)");
  Video meas = meas_in;
  for (float& v : meas.data) v /= ymax;
  r.measurement_scale = 1.f / ymax, r.measurement_max = ymax;

  // Every method works on the scaled measurements; its frames come back in the unit of the
  // measurements as given (A x = y with the PSF at sum 1 per channel), an interrupted run's too.
  auto to_unit = [ymax](Video& x) {
    for (float& v : x.data) v *= ymax;
  };
  try {
    if (r.solver == "inr") reconstruct_inr(be, psf, meas, ymax, inr_opts, o, obs, r);
    else if (r.solver == "udn") reconstruct_udn(be, psf, meas, meas_in, ymax, o, obs, r);
    else reconstruct_baseline(be, psf, meas, o, obs, r);
  } catch (InrInterrupted& stop) {
    to_unit(stop.partial.rec);
    throw;
  } catch (BaselineInterrupted& stop) {
    to_unit(stop.partial.rec);
    throw;
  }
  to_unit(r.frames);
  // Negative values (ADMM's x before it meets its non-negative split, Wiener's ringing) are
  // left as they are; the display scale maps the largest value to full scale.
  const float xmax = max_value(r.frames);
  r.output_scale = xmax > 0 ? 1.f / xmax : 1.f;
  if (!o.truth.data.empty() && !r.frames.data.empty()) r.quality = quality(o.truth, r.frames);  // (a shard has none)
  if (!r.motion.data.empty() && !o.truth.data.empty() && o.truth_motion.shape == r.motion.shape)
    r.motion_error = object_motion_error(r.motion, o.truth_motion, o.truth);
  return r;
}

Result join_shards(std::vector<InrResult> shards, const Shape& video, float ymax, double zero) {
  if (shards.empty()) bad_input("join_shards: no shards");
  InrResult all = std::move(shards.front());
  for (size_t k = 1; k < shards.size(); ++k) {
    InrResult& sh = shards[k];
    for (WindowOutput& p : sh.parts) all.parts.push_back(std::move(p));
    all.history.insert(all.history.end(), sh.history.begin(), sh.history.end());
    all.steps += sh.steps, all.windows += sh.windows, all.rollbacks += sh.rollbacks, all.early_stops += sh.early_stops;
    all.seconds += sh.seconds;
    all.ceiling_fraction = std::max(all.ceiling_fraction, sh.ceiling_fraction);
    // The last window's model, as one run reports it.
    all.held_out_step = sh.held_out_step, all.warm_start_steps = sh.warm_start_steps, all.config = sh.config;
    all.parameter_values = std::move(sh.parameter_values), all.parameters = sh.parameters, all.final_loss = sh.final_loss;
  }
  all.seconds_per_step = all.steps > 0 ? all.seconds / all.steps : 0;
  check_windows(all.spans, all.parts, video);
  Result r;
  r.method = r.solver = "inr";
  r.seconds = all.seconds;
  r.zero_residual = zero;
  r.measurement_scale = 1.f / ymax, r.measurement_max = ymax;
  all.rec = Video(video);
  join_windows(all);
  finish_inr(std::move(all), video, r);
  for (float& v : r.frames.data) v *= ymax;  // as reconstruct() gives them
  const float xmax = max_value(r.frames);
  r.output_scale = xmax > 0 ? 1.f / xmax : 1.f;
  return r;
}


std::vector<WindowSpan> inr_windows(const Video& meas, const Options& o, long saturated) {
  const VideoSummary v = summarize(meas, o, saturated);
  return window_spans(v.shape.frames, v.window, v.overlap);
}

VideoSummary summarize(const Video& meas_in, const Options& o, long saturated) {
  const Shape& s = meas_in.shape;
  check_options(o, s.frames);
  if (o.method != "inr") bad_setting("method", o.method, "a summary is for a sharded INR run");
  VideoSummary v;
  v.shape = s, v.saturated = saturated;
  const std::string preset = o.inr.preset.value_or("auto");
  if (preset == "auto" || preset == "fast") v.plan = make_plan(meas_in, saturated);
  if (preset == "auto" && !o.inr.motion && v.plan->solver != "inr" && o.shard.count > 0) refuse_sharded(o.shard, v.plan->solver);
  v.ymax = max_value(meas_in);
  if (!(v.ymax > 0)) bad_setting("meas", s.str(), "the measurements are all zero (after background subtraction?)");
  Video meas = meas_in;
  for (float& x : meas.data) x /= v.ymax;
  const Plan* plan = preset == "auto" ? &*v.plan : nullptr;
  v.noise_floor = noise_floor_of(plan, meas, v.ymax);
  v.zero_residual = zero_residual(meas);
  const InrConfig cfg = inr_config(o.inr, plan ? std::optional<InrConfig>(plan_config(*plan)) : std::nullopt, s.frames);
  const WindowLayout l = window_layout(o.inr, plan, cfg, s.frames);
  v.window = l.window > 0 ? std::min(l.window, s.frames) : s.frames, v.overlap = l.overlap;
  v.holdout = checked_holdout(default_holdout(o.inr, plan), bool(o.inr.holdout), l.window, l.overlap, meas, o.weights);
  if (o.shard.count > 0) shard_frames(v, o.shard.index, o.shard.count);  // more shards than windows: refused
  return v;
}

WindowRange shard_frames(const VideoSummary& v, int index, int count) {
  const std::vector<WindowSpan> spans = window_spans(v.shape.frames, v.window, v.overlap);
  const WindowRange r = shard_windows(int(spans.size()), index, count);
  return {spans[size_t(r.first)].f0, spans[size_t(r.end) - 1].f0 + spans[size_t(r.end) - 1].n};
}

}  // namespace stinr::pipeline
