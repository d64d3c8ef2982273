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
               const Video& weights, const Observer& obs) {
  InrSpec run;
  run.preset = o.preset.value_or("auto");
  if (run.preset == "auto" && !plan) bad_setting("preset", "'auto'", "needs the plan of the data (make_plan)");
  const std::optional<InrConfig> base = plan ? std::optional<InrConfig>(plan_config(*plan)) : std::nullopt;
  run.config = inr_config(o, base, meas.shape.frames);
  run.window = o.window.value_or(plan ? plan->window : 0);
  // The fast preset fits with validation: the held-out loss keeps its best parameters and stops
  // it (measured: docs/inr.md, "The fast preset"); other presets without, unless asked.
  const bool fast = run.preset == "fast";
  run.patience = o.patience.value_or(0);  // off by default: it measured worse (docs/inr.md)
  run.holdout = checked_holdout(o.holdout.value_or(plan ? plan->holdout : fast ? kHoldout : 0), bool(o.holdout), run.window,
                                meas, weights);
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
  if (run.warm_start_steps > 0)
    run.warm_start = warm_start_frames(be, psf, meas, plan ? plan->warm_start_tv : kDefaultTvFista, weights, obs);
  return run;
}

Video warm_start_frames(Backend& be, const Video& psf, const Video& meas, float tv, const Video& weights,
                        const Observer& obs) {
  BaselineSpec ws;
  ws.method = "fista", ws.iters = 200, ws.window = 0;
  ws.tv = tv, ws.weights = weights;
  Video x;
  try {
    x = run_baseline(be, psf, meas, ws, obs).rec;
  } catch (const BaselineInterrupted& stop) {
    throw Error(ErrorKind::Interrupted, "interrupted in the INR's warm start (its FISTA-TV frames, iteration " +
                                            std::to_string(stop.iteration) +
                                            "), before the INR's first step: nothing to resume or keep; rerun it");
  }
  for (float& v : x.data) v = std::max(v, 0.f);
  return x;
}

namespace {

// The finished windows from a checkpoint, into st; returns the frame the run goes on from.
int restore_finished(const InrCheckpoint& c, int window, RunState& st) {
  InrResult& res = st.res;
  const Shape& s = res.rec.shape;
  const int start = c.window_f0;
  if (start < 0 || start >= s.frames || start % window != 0 || c.rec.size() != size_t(start) * s.channels * s.plane() ||
      c.motion.size() != size_t(start) * 2 * s.plane())
    bad_input("the checkpoint does not fit this video (window at frame " + std::to_string(start) + ")");
  std::copy(c.rec.begin(), c.rec.end(), res.rec.data.begin());
  std::copy(c.motion.begin(), c.motion.end(), res.motion.data.begin());
  res.residual = c.residual;
  res.steps = c.steps_done;
  res.rollbacks = c.rollbacks;
  res.windows = start / window;
  res.history = c.history;
  st.seconds_before = c.seconds;
  return start;
}

}  // namespace

InrResult run_inr(Backend& be, const Video& psf, const Video& meas, const InrSpec& spec, const InrHooks& hooks,
                  const Observer& obs, const DivergenceGuard& guard) {
  if (!spec.truth.data.empty() && !(spec.truth.shape == meas.shape))
    bad_setting("truth", spec.truth.shape.str(), "must have the measurements' shape " + meas.shape.str());
  const Shape& s = meas.shape;
  if (s.height < kInrMinSide || s.width < kInrMinSide)
    bad_input("the INR needs frames of at least " + std::to_string(kInrMinSide) + "x" + std::to_string(kInrMinSide) +
              " pixels, got " + std::to_string(s.height) + "x" + std::to_string(s.width));
  const int F = s.frames, window = spec.window > 0 ? std::min(spec.window, F) : F;
  InrConfig cfg = with_noise_priors(spec.config, spec, s);
  if (cfg.half_storage && be.kind() == BackendKind::Cpu)
    obs.note("fp16 on the CPU backend: weights and hidden activations are stored as halves, with the bits a GPU gets; it "
             "saves their memory, but its conversions make it run slower than fp32 here (docs/inr.md)");
  Shape one_window = s;
  one_window.frames = window;
  fit_memory_budget(be, one_window, spec.preset, cfg, obs);
  RunState st;
  st.res.rec = Video(s);
  st.res.motion = Video(Shape{F, 2, s.height, s.width});
  st.res.window = window;
  const int start = hooks.resume ? restore_finished(*hooks.resume, window, st) : 0;
  const WindowInputs in{be, psf, spec, hooks, obs, guard};
  for (int f0 = start; f0 < F; f0 += window, ++st.res.windows)
    fit_window(in, meas.frames(f0, std::min(window, F - f0)), f0, hooks.resume && f0 == start ? hooks.resume : nullptr, cfg, st);
  st.res.seconds = st.elapsed();
  st.res.seconds_per_step = st.res.steps > 0 ? st.res.seconds / st.res.steps : 0;
  return std::move(st.res);
}

}  // namespace stinr::pipeline
