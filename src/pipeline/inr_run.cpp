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

using Clock = std::chrono::steady_clock;

// What run_inr carries from window to window: the result so far, the clock (seconds of work
// before a resume continue), and the checkpoint clock.
struct RunState {
  InrResult res;
  double seconds_before = 0;
  Clock::time_point t0 = Clock::now();
  CheckpointClock checkpoints;
  double elapsed() const { return seconds_before + std::chrono::duration<double>(Clock::now() - t0).count(); }
};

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

// One window [f0, f0 + y.frames): the warm start, then the INR on the measurements through the
// drive loop with the plateau and validation stops, checkpoints and the history, the kept
// parameters, and a fit again with a wider ceiling when it reached the output ceiling. `resume`:
// this window's checkpoint, or null. Its frames, motion and sums go into st.res.
void fit_window(Backend& be, const Video& psf, const Video& y, int f0, const InrSpec& spec, const InrHooks& hooks,
                const Observer& obs, const DivergenceGuard& guard, const InrCheckpoint* resume, InrConfig& cfg, RunState& st) {
  InrResult& res = st.res;
  const int n = y.shape.frames;
  const std::string frames = std::to_string(f0) + "-" + std::to_string(f0 + n - 1);
  // The output's ceiling (the sigmoid-shaped map saturates there): from per-frame FISTA-TV (the
  // warm start's frames when there are some), so a moving bright object is not underestimated
  // as the mean of the frames would; widened below whenever a fit reaches it.
  const Video ws = spec.warm_start_steps > 0 && !spec.warm_start.data.empty() ? spec.warm_start.frames(f0, n) : Video();
  cfg.output_scale = (ws.data.empty() ? output_scale_estimate(be, psf, y) : output_scale_from(ws)) *
                     (cfg.output_kind == kOutputSigmoid ? 1.f : 1.f / 1.5f);
  if (resume && resume->output_scale > 0) cfg.output_scale = resume->output_scale;
  Video w = spec.weights.data.empty() ? Video() : spec.weights.frames(f0, n);
  // Validation: a random spec.holdout of the (unsaturated) measurement values is left out of
  // the training loss; the parameters where their loss was lowest are the result.
  const Video held = hold_out(w, y.shape, spec.holdout, cfg.seed, f0);
  for (int attempt = 0;; ++attempt) {
    const bool resuming = resume && attempt == 0;
    std::vector<float> warm;
    if (spec.warm_start_steps > 0 && !ws.data.empty() && !resuming)
      warm = warm_start_fit(be, cfg, ws, spec.warm_start_steps, f0, hooks.resume != nullptr, guard, obs);
    Inr inr(be, psf, y, cfg, w);
    WindowResidual window_residual(be, psf, y, w);
    if (!held.data.empty()) inr.set_holdout(held);
    if (!warm.empty()) inr.set_parameter_values(warm);
    res.parameters = inr.parameters();
    // The divergence guard's best loss, the stops' state; on resume, all from the checkpoint.
    double best0 = std::numeric_limits<double>::infinity();
    PlateauStop plateau;
    ValidationStop validation;
    if (resuming) {
      inr.restore(resume->state);
      best0 = resume->best_loss;
      st.checkpoints.last_it = inr.iteration();
      plateau.best = resume->plateau_best, plateau.step = resume->plateau_step;
      validation.best = resume->holdout_best, validation.step = resume->holdout_step, validation.params = resume->holdout_params;
    }
    // Every 60th of the schedule, on the guard's check steps (multiples of its interval), so a
    // resumed run validates where an uninterrupted one does.
    const int held_every = std::max(guard.check_every, (cfg.iterations / 60) / guard.check_every * guard.check_every);
    double last_loss = -1;  // of the last check, which is always the last step's
    const std::string label = "inr frames " + frames;
    std::optional<Progress> progress;
    progress.emplace(obs, label, cfg.iterations);
    // The drive loop (recon/drive.hpp): the guard checks at fixed steps, so an interrupted and
    // resumed run checks (and rolls back) exactly where an uninterrupted one does; checkpoints,
    // validation and the early stops happen at those steps, after each advance.
    InrDriven driven{inr, cfg};
    DriveHooks drive_hooks;
    drive_hooks.loss_every = std::max(1, cfg.iterations / 20);
    drive_hooks.on_step = [&](int it, double loss) { progress->step(it, loss); };
    drive_hooks.on_rollback = [&](const std::string& what) { obs.note(what); };
    drive_hooks.loss_name = "loss", drive_hooks.halved = "learning rates";
    drive_hooks.settings = [&] {
      return "lower lr_object (now " + num(cfg.lr_object * inr.lr_scale()) + ") and lr_motion (now " +
             num(cfg.lr_motion * inr.lr_scale()) + ")";
    };
    Driver<InrDriven> d(driven, label, best0, guard, drive_hooks, res.rollbacks);
    // What a checkpoint holds besides the window's state.
    auto checkpoint = [&](const InrState& state) {
      InrCheckpoint c;
      const Shape& s = res.rec.shape;
      c.window_f0 = f0, c.steps_done = res.steps, c.rollbacks = d.rollbacks(), c.best_loss = d.best();
      c.plateau_best = plateau.best, c.plateau_step = plateau.step;
      c.holdout_best = validation.best, c.holdout_step = validation.step, c.holdout_params = validation.params;
      c.residual = res.residual, c.state = state, c.history = res.history, c.output_scale = cfg.output_scale;
      c.seconds = st.elapsed();
      c.rec.assign(res.rec.data.begin(), res.rec.data.begin() + long(size_t(f0) * s.channels * s.plane()));
      c.motion.assign(res.motion.data.begin(), res.motion.data.begin() + long(size_t(f0) * 2 * s.plane()));
      hooks.checkpoint(std::move(c));
    };
    while (d.advance()) {
      const int it = inr.iteration();
      const bool check = d.checked() || d.rolled_back();
      if (hooks.observe && hooks.observe_every > 0 && (it % hooks.observe_every == 0 || inr.done())) hooks.observe(it, inr, f0);
      const bool stop = obs.stopped();
      const bool save = hooks.checkpoint && check && !inr.done() &&
                        st.checkpoints.due(it, hooks.checkpoint_every, hooks.checkpoint_seconds);
      bool plateaued = false, validated = false;
      if (d.checked()) {
        const double loss = d.loss();
        last_loss = loss;
        plateaued = plateau.test(it, loss, spec.noise_floor, spec.plateau_tol, spec.patience, inr.done());
        if (!held.data.empty() && (it % held_every == 0 || inr.done()))
          validated = validation.test(inr, it, int(spec.holdout_patience * cfg.iterations), inr.done());
        if (d.shown() && spec.history) {  // the rendered window's residual (and quality), its loss as the objective
          LossPoint p;
          p.batch = res.windows, p.iteration = it, p.objective = loss;
          const Video r = inr.render();
          p.data_residual = window_residual(r);
          if (!spec.truth.data.empty()) score(p, spec.truth.frames(f0, n), r);
          p.seconds = st.elapsed();
          res.history.push_back(p);
        }
      }
      // A checkpoint holds the last checked state: resuming replays the steps after it. Never at
      // a step where the window stops early: a run resumed from there would take the steps after
      // it before testing again, and stop later than the uninterrupted one (an interrupt there
      // lets the window end; the next window's first step honours it).
      const bool early = plateaued || validated;
      if ((save || stop) && !early) {
        if (hooks.checkpoint) checkpoint(d.good());
        st.checkpoints.reset(it);
      }
      if (stop && !early) {
        progress.reset();
        inr.restore(d.good());
        const Video r = inr.render();  // the current frames of this window; later ones stay 0
        std::copy(r.data.begin(), r.data.end(), res.rec.plane(f0, 0));
        res.config = cfg;
        res.rollbacks = d.rollbacks();
        throw InrInterrupted{std::move(res), d.good().k, f0};
      }
      if (plateaued) {
        ++res.early_stops;
        progress->step(it, last_loss);
        obs.note("inr: the loss" + std::string(spec.noise_floor > 0 ? " above the noise floor" : "") + " has not fallen by " +
                 num(100 * spec.plateau_tol) + "% since step " + std::to_string(plateau.step) + ": stopping at step " +
                 std::to_string(it) + " of " + std::to_string(cfg.iterations));
        break;
      }
      if (validated) {
        ++res.early_stops;
        obs.note("inr: the held-out loss has not fallen since step " + std::to_string(validation.step) + ": stopping at step " +
                 std::to_string(it) + " of " + std::to_string(cfg.iterations));
        break;
      }
    }
    res.rollbacks = d.rollbacks();
    progress.reset();
    if (!validation.params.empty() && validation.step != inr.iteration()) {
      inr.set_parameter_values(validation.params);
      obs.note("inr: frames " + frames + " from step " + std::to_string(validation.step) + ", where the held-out loss was lowest");
    }
    res.held_out_step = validation.step;
    res.final_loss = last_loss;
    res.steps += inr.iteration();
    const Video r = inr.render();
    // A fit that reaches the ceiling is clipped there (a flat, textureless object): widen and fit
    // the window again (rare once the ceiling comes from per-frame FISTA-TV).
    const double at = cfg.output_kind == kOutputSigmoid ? at_ceiling(r, cfg.output_scale) : 0;
    if (at > kCeilingFraction) {
      if (attempt < kMaxWidenings) {
        obs.note("inr: " + num(100 * at, 3) + "% of the values of frames " + frames + " are at the output ceiling " +
                 num(cfg.output_scale, 4) + ": widening it to " + num(cfg.output_scale * kWidening, 4) +
                 " and fitting the window again");
        cfg.output_scale *= kWidening;
        continue;
      }
      obs.note("inr: " + num(100 * at, 3) + "% of the values of frames " + frames + " are still at the output ceiling after " +
               std::to_string(kMaxWidenings) + " widenings");
    }
    res.ceiling_fraction = std::max(res.ceiling_fraction, at);
    std::copy(r.data.begin(), r.data.end(), res.rec.plane(f0, 0));
    res.residual += window_residual(r);
    window_motion(inr, f0, n, res.motion);
    res.parameter_values = inr.parameter_values();
    res.config = cfg;
    return;
  }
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
  for (int f0 = start; f0 < F; f0 += window, ++st.res.windows)
    fit_window(be, psf, meas.frames(f0, std::min(window, F - f0)), f0, spec, hooks, obs, guard,
               hooks.resume && f0 == start ? hooks.resume : nullptr, cfg, st);
  st.res.seconds = st.elapsed();
  st.res.seconds_per_step = st.res.steps > 0 ? st.res.seconds / st.res.steps : 0;
  return std::move(st.res);
}

}  // namespace stinr::pipeline
