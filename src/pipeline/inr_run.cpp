#include "pipeline/inr_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/settings.hpp"
#include "pipeline/baselines.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "inr/motion_field.hpp"
#include "core/format.hpp"
#include "recon/diffuser_model.hpp"
#include "pipeline/inr_driven.hpp"
#include "pipeline/inr_services.hpp"
#include "pipeline/inr_window.hpp"
#include "recon/drive.hpp"

namespace stinr::pipeline {

InrSpec inr_spec(Backend& be, const Video& psf, const Video& meas, const InrOptions& o, const Plan* plan,
               const Video& weights, const Observer& obs, int shard_index, int shard_count, const VideoSummary* whole) {
  check_inr_fits(whole ? whole->shape : meas.shape);  // before any work (the warm start)
  InrSpec run;
  run.preset = o.preset.value_or("auto");
  if (run.preset == "auto" && !plan) bad_setting("preset", "'auto'", "needs the plan of the data (make_plan)");
  const int F = whole ? whole->shape.frames : meas.shape.frames;
  const std::optional<InrConfig> base = plan ? std::optional<InrConfig>(plan_config(*plan)) : std::nullopt;
  run.config = inr_config(o, base, F);
  const WindowLayout layout = window_layout(o, plan, run.config, F);
  run.window = layout.window, run.overlap = layout.overlap;
  run.patience = o.patience.value_or(0);  // off by default: it measured worse (docs/inr.md)
  run.holdout = whole ? whole->holdout
                      : checked_holdout(default_holdout(o, plan), bool(o.holdout), run.window, run.overlap, meas, weights);
  run.warm_start_steps = o.warm_start.value_or(plan ? plan->warm_start_steps : 0);
  run.weights = weights;
  if (o.tv_factor) {
    if (!plan) bad_setting("tv_factor", num(*o.tv_factor), "scales the plan's weight: needs the preset auto (or give tv)");
    run.config.tv = *o.tv_factor * plan->tv_frame;
  }
  // The motion priors are weighed against the plan's noise estimate: without a plan they would
  // do nothing, so they are refused rather than ignored.
  const char* needs_plan = "is weighed against the plan's noise estimate: needs the preset auto";
  for (const auto& [name, v] : {std::pair{"motion_prior", o.motion_prior}, {"motion_tv", o.motion_tv}, {"motion_gate", o.motion_gate}})
    if (!plan && v && *v > 0) bad_setting(name, num(*v), needs_plan);
  run.motion_prior = o.motion_prior.value_or(plan ? plan->motion_prior : 0.f);
  run.motion_tv = o.motion_tv.value_or(plan ? plan->motion_tv : 0.f);
  run.motion_gate = o.motion_gate.value_or(plan ? plan->motion_gate : 0.f);
  // A shard's windows, and the frames they need (with a summary, the measurements are those).
  int a = 0, b = meas.shape.frames;
  if (shard_count > 0) {
    const std::vector<WindowSpan> spans = window_spans(F, run.window, run.overlap);
    const WindowRange r = shard_windows(int(spans.size()), shard_index, shard_count);
    run.first_window = r.first, run.end_window = r.end;
    a = spans[size_t(r.first)].f0, b = spans[size_t(r.end) - 1].f0 + spans[size_t(r.end) - 1].n;
  }
  if (whole) {
    if (shard_count == 0 || meas.shape.frames != b - a)
      bad_setting("meas", meas.shape.str(), "a shard given the video's summary takes frames " + std::to_string(a) + "-" +
                                                std::to_string(b - 1) + " of its " + std::to_string(F) + " and no others");
    run.video = whole->shape, run.frame_offset = a;
    a = 0, b = meas.shape.frames;  // the measurements are the shard's frames
  }
  // The warm start's frames (FISTA-TV frame by frame: those of a shard's windows are the same
  // values as in a run over every frame).
  const std::string ws_method = o.warm_start_method.value_or(plan ? plan->warm_start_solver : "fista");
  if (ws_method != "fista" && ws_method != "fista-st")
    bad_setting("warm_start_method", "'" + ws_method + "'", "expected fista or fista-st");
  if (ws_method == "fista-st" && !plan)
    bad_setting("warm_start_method", "'fista-st'", "takes the plan's space-time weights: needs the preset auto");
  run.warm_start_method = ws_method;
  if (run.warm_start_steps > 0 && ws_method == "fista-st") {
    run.warm_start_st = plan->st;  // each window's own (inr_window.cpp)
  } else if (run.warm_start_steps > 0) {
    const float tv = plan ? plan->warm_start_tv : kDefaultTvFista;
    const bool all = a == 0 && b == meas.shape.frames;
    Video part = warm_start_frames(be, psf, all ? meas : meas.frames(a, b - a), tv,
                                   weights.data.empty() || all ? weights : weights.frames(a, b - a), obs);
    if (all) {
      run.warm_start = std::move(part);
    } else {  // the frames outside the shard are never read
      run.warm_start = Video(meas.shape);
      std::copy(part.data.begin(), part.data.end(), run.warm_start.plane(a, 0));
    }
  }
  return run;
}

double default_holdout(const InrOptions& o, const Plan* plan) {
  // The fast preset fits with validation: the held-out loss keeps its best parameters and stops
  // it (measured: docs/inr.md, "The fast preset"); other presets without, unless asked.
  return o.holdout.value_or(plan ? plan->holdout : o.preset.value_or("auto") == "fast" ? kHoldout : 0);
}

WindowLayout window_layout(const InrOptions& o, const Plan* plan, const InrConfig& config, int frames) {
  WindowLayout l;
  l.window = o.window.value_or(plan ? plan->window : 0);
  // The plan's rule (plan_overlap) for a named preset too.
  l.overlap = o.overlap.value_or(plan ? plan->overlap : plan_overlap(frames, l.window, config.motion));
  return l;
}

Video warm_start_frames(Backend& be, const Video& psf, const Video& meas, float tv, const Video& weights,
                        const Observer& obs, const std::optional<WarmStartSt>& st) {
  BaselineSpec ws;
  ws.method = "fista", ws.iters = 200, ws.window = 0;
  ws.tv = tv, ws.weights = weights;
  if (st) {
    ws.method = "fista-st", ws.tv = st->weights.tv, ws.tv_time = st->weights.tv_time;
    ws.window = st->window, ws.overlap = st->overlap;
  }
  Video x;
  try {
    x = run_baseline(be, psf, meas, ws, obs).rec;
  } catch (const BaselineInterrupted& stop) {
    throw Error(ErrorKind::Interrupted, "interrupted in the INR's warm start (its " + ws.method + " frames, iteration " +
                                            std::to_string(stop.iteration) +
                                            "), before the INR's first step: nothing to resume or keep; rerun it");
  }
  for (float& v : x.data) v = std::max(v, 0.f);
  return x;
}

namespace {

// The finished windows of this run from a checkpoint, into st; returns the window it goes on
// with. Every count is checked against the video first.
int restore_finished(const InrCheckpoint& c, const std::vector<WindowSpan>& spans, int first, int end, RunState& st) {
  InrResult& res = st.res;
  const Shape& s = res.rec.shape;
  int k = first;
  while (k < end && spans[size_t(k)].f0 != c.window_f0) ++k;
  size_t frames = 0;
  for (int i = first; i < std::min(k, end); ++i) frames += size_t(spans[size_t(i)].n);
  const size_t frame = size_t(s.channels) * s.plane(), field = 2 * s.plane();
  if (k == end || c.rec.size() != frames * frame || (!c.motion.empty() && c.motion.size() != frames * field) ||
      c.window_steps.size() != size_t(k - first) || c.frame_residuals.size() != frames)
    bad_input("the checkpoint does not fit this video (window at frame " + std::to_string(c.window_f0) + ")");
  size_t at = 0;
  for (int i = first; i < k; ++i) {
    const WindowSpan& w = spans[size_t(i)];
    WindowOutput part;
    part.index = i, part.f0 = w.f0, part.steps = c.window_steps[size_t(i - first)];
    part.rec = Video(Shape{w.n, s.channels, s.height, s.width});
    std::copy(c.rec.begin() + long(at * frame), c.rec.begin() + long((at + w.n) * frame), part.rec.data.begin());
    if (!c.motion.empty()) {
      part.motion = Video(Shape{w.n, 2, s.height, s.width});
      std::copy(c.motion.begin() + long(at * field), c.motion.begin() + long((at + w.n) * field), part.motion.data.begin());
    }
    part.frame_residual.assign(c.frame_residuals.begin() + long(at), c.frame_residuals.begin() + long(at + w.n));
    at += size_t(w.n);
    res.parts.push_back(std::move(part));
  }
  res.steps = c.steps_done;
  res.rollbacks = c.rollbacks;
  res.windows = k - first;
  res.history = c.history;
  st.seconds_before = c.seconds;
  return k;
}

}  // namespace

void join_windows(InrResult& r) {
  const Shape video = r.rec.shape;
  r.rec = blend_windows(r.spans, r.parts, video);
  r.motion = owner_motion(r.spans, r.parts, video);
  r.residual = blended_residual(r.spans, r.parts);
}

Trajectories trajectories(const InrResult& r) { return stitched_tracks(r.spans, r.parts, r.rec); }

InrResult run_inr(Backend& be, const Video& psf, const Video& meas, const InrSpec& spec, const InrHooks& hooks,
                  const Observer& obs, const DivergenceGuard& guard) {
  if (!spec.truth.data.empty() && !(spec.truth.shape == meas.shape))
    bad_setting("truth", spec.truth.shape.str(), "must have the measurements' shape " + meas.shape.str());
  const Shape s = spec.video.frames > 0 ? spec.video : meas.shape;  // the whole video's
  check_inr_fits(s);
  const int F = s.frames, window = spec.window > 0 ? std::min(spec.window, F) : F;
  const std::vector<WindowSpan> spans = window_spans(F, window, spec.overlap);
  const int first = spec.first_window, end = spec.end_window > 0 ? spec.end_window : int(spans.size());
  if (first < 0 || first >= end || end > int(spans.size()))
    bad_setting("windows", std::to_string(first) + "-" + std::to_string(end - 1),
                "the video has windows 0-" + std::to_string(spans.size() - 1));
  InrConfig cfg = with_noise_priors(spec.config, spec, s);
  if (cfg.half_storage && be.kind() == BackendKind::Cpu)
    obs.note("fp16 on the CPU backend: weights and hidden activations are stored as halves, with the bits a GPU gets; it "
             "saves their memory, but its conversions make it run slower than fp32 here (docs/inr.md)");
  Shape one_window = s;
  one_window.frames = window;
  fit_memory_budget(be, one_window, spec.preset, cfg, obs);
  RunState st;
  // The whole video's frames, for the join (a shard's windows are joined by join_shards: it keeps
  // only the shape, and an interrupt fills its frames so far).
  const bool all = first == 0 && end == int(spans.size());
  if (all) st.res.rec = Video(s);
  else st.res.rec.shape = s;
  st.res.window = window, st.res.overlap = spans.size() > 1 ? spec.overlap : 0, st.res.spans = spans;
  const int start = hooks.resume ? restore_finished(*hooks.resume, spans, first, end, st) : first;
  const WindowInputs in{be, psf, spec, hooks, obs, guard};
  const int off = spec.frame_offset;  // the measurements' first frame in the video
  for (int k = start; k < end; ++k, ++st.res.windows) {
    const WindowSpan& w = spans[size_t(k)];
    if (w.f0 - off < 0 || w.f0 - off + w.n > meas.shape.frames)
      bad_setting("meas", meas.shape.str(), "holds frames " + std::to_string(off) + "-" + std::to_string(off + meas.shape.frames - 1) +
                                                ", not window " + std::to_string(k) + "'s");
    fit_window(in, meas.frames(w.f0 - off, w.n), k, w.f0, hooks.resume && k == start ? hooks.resume : nullptr, cfg, st);
  }
  if (all) join_windows(st.res);
  st.res.seconds = st.elapsed();
  st.res.seconds_per_step = st.res.steps > 0 ? st.res.seconds / st.res.steps : 0;
  return std::move(st.res);
}

}  // namespace stinr::pipeline
