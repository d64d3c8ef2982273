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
#include "recon/drive.hpp"

namespace stinr::pipeline {
namespace {

// The INR as an algorithm for the drive loop (recon/drive.hpp): its loss as the checked value, its
// state for rollbacks, and a rollback halving both learning rates.
struct InrDriven {
  Inr& inr;
  const InrConfig& cfg;
  void step() { inr.step(); }
  bool done() const { return inr.done(); }
  int iteration() const { return inr.iteration(); }
  double data_residual() {
    loss = inr.loss();
    return loss;
  }
  // The guard's value: the batch's loss relative to its measurements' energy, so that batches of
  // bright and dark frames compare (recon/drive.hpp); from the loss data_residual() just computed.
  // Batches are of different frames, some fitted better than others (a fast object early in a
  // fit): no ratio of two of them is divergence while the fit beats the zero image (1).
  double guard_value() const { return inr.relative(loss); }
  double guard_floor() const { return 1.0; }
  double loss = 0;
  InrState state() const { return inr.state(); }
  void restore(const InrState& s) { inr.restore(s); }
  std::string halve(InrState& s) const {
    s.lr_scale *= 0.5f;
    return "learning rates halved to " + num(cfg.lr_object * s.lr_scale) + " (object) and " + num(cfg.lr_motion * s.lr_scale) +
           " (motion)";
  }
};

}  // namespace

InrRun inr_run(Backend& be, const Video& psf, const Video& meas, const InrOptions& o, const Plan* plan,
               const Video& weights, const Observer& obs) {
  InrRun run;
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

InrResult run_inr(Backend& be, const Video& psf, const Video& meas, const InrRun& spec, const InrHooks& hooks,
                  const Observer& obs, const DivergenceGuard& guard) {
  InrConfig cfg = spec.config;
  if (!spec.truth.data.empty() && !(spec.truth.shape == meas.shape))
    bad_setting("truth", spec.truth.shape.str(), "must have the measurements' shape " + meas.shape.str());
  if (meas.shape.height < kInrMinSide || meas.shape.width < kInrMinSide)
    bad_input("the INR needs frames of at least " + std::to_string(kInrMinSide) + "x" + std::to_string(kInrMinSide) +
              " pixels, got " + std::to_string(meas.shape.height) + "x" + std::to_string(meas.shape.width));
  const Shape& s = meas.shape;
  const int F = s.frames, window = spec.window > 0 ? std::min(spec.window, F) : F;
  // The motion priors in the INR's coordinates, where a pixel is 1 / px (the image spans 2).
  const double px = 0.25 * (s.width + s.height);
  if (spec.motion_prior > 0 && spec.noise_floor > 0) cfg.motion_l2 = float(spec.motion_prior * spec.noise_floor / s.channels * px * px);
  if (spec.motion_tv > 0 && spec.noise_floor > 0) {
    cfg.motion_tv = float(spec.motion_tv * spec.noise_floor / s.channels * px);
    cfg.motion_tv_eps = float(kMotionTvEpsPx / px);
  }
  if (spec.motion_gate > 0 && spec.noise_floor > 0) cfg.motion_gate = float(spec.motion_gate * spec.noise_floor / s.channels);
  if (cfg.half_storage && be.kind() == BackendKind::Cpu)
    obs.note("fp16 on the CPU backend: weights and hidden activations are stored as halves, with the bits a GPU gets; it "
             "saves their memory, but its conversions make it run slower than fp32 here (docs/inr.md)");
  {  // The memory budget, before anything is allocated: the INR's buffers on the backend's memory.
    Shape w = s;
    w.frames = window;
    double need = double(inr_memory_bytes(w, cfg));
    const double have = double(be.memory_bytes());
    if (have > 0 && need > 0.9 * have && cfg.batched_step) {
      // A step's frames together hold their activations together: frame by frame needs less.
      InrConfig one = cfg;
      one.batched_step = false;
      const double less = double(inr_memory_bytes(w, one));
      if (less < need) {
        if (less <= 0.9 * have)
          obs.note("the INR runs each step frame by frame: the batched step needs about " + num(need / (1 << 20), 4) +
                   " MiB of the " + num(have / (1 << 20), 4) + " MiB available (same results, slower on a GPU)");
        cfg.batched_step = false;
        need = less;
      }
    }
    if (have > 0 && need > 0.9 * have) {
      auto mib = [](double b) { return num(b / (1 << 20), 4) + " MiB"; };
      std::string fits;  // what would fit: a smaller preset, more downsampling
      for (const char* p : {"medium", "small", "tiny"}) {
        InrConfig c = inr_preset(p);
        c.batched_step = false;  // the least it needs
        c.enc_levels = cfg.enc_levels, c.t_levels = cfg.t_levels, c.motion_xy_levels = cfg.motion_xy_levels, c.ema = cfg.ema;
        const double b = double(inr_memory_bytes(w, c));
        if (b <= 0.9 * have && b < need) {
          fits = "the preset " + std::string(p) + " (about " + mib(b) + ")";
          break;
        }
      }
      for (int d = 2; d <= 16; d *= 2) {
        Shape ws = w;
        ws.height /= d, ws.width /= d;
        if (ws.height < kInrMinSide || ws.width < kInrMinSide) break;
        const double b = double(inr_memory_bytes(ws, cfg));
        if (b <= 0.9 * have) {
          fits += (fits.empty() ? "" : ", or ") + std::to_string(d) + "x more downsampling (about " + mib(b) + ")";
          break;
        }
      }
      throw Error(ErrorKind::OutOfResources,
                  "the INR needs about " + mib(need) + " for frames of " + std::to_string(s.height) + "x" +
                      std::to_string(s.width) + " (preset " + spec.preset + "), " +
                      (be.kind() == BackendKind::Cpu ? "the machine has " + mib(have) + " available"
                                                     : "the device " + be.device_name() + " has " + mib(have)) +
                      (fits.empty() ? ": nothing smaller fits either" : "; this would fit: " + fits));
    }
  }
  InrResult res;
  res.rec = Video(s);
  res.motion = Video(Shape{F, 2, s.height, s.width});
  res.window = window;
  const InrCheckpoint* resume = hooks.resume;
  int start = 0;
  if (resume) {  // the finished windows come from the checkpoint
    start = resume->window_f0;
    if (start < 0 || start >= F || start % window != 0 || resume->rec.size() != size_t(start) * s.channels * s.plane() ||
        resume->motion.size() != size_t(start) * 2 * s.plane())
      bad_input("the checkpoint does not fit this video (window at frame " + std::to_string(start) + ")");
    std::copy(resume->rec.begin(), resume->rec.end(), res.rec.data.begin());
    std::copy(resume->motion.begin(), resume->motion.end(), res.motion.data.begin());
    res.residual = resume->residual;
    res.steps = resume->steps_done;
    res.rollbacks = resume->rollbacks;
    res.windows = start / window;
    res.history = resume->history;
  }
  const double seconds_before = resume ? resume->seconds : 0;  // of the run before it was resumed
  const auto t0 = std::chrono::steady_clock::now();
  auto last_checkpoint = t0;
  int last_checkpoint_it = 0;
  for (int f0 = start; f0 < F; f0 += window, ++res.windows) {
    const int n = std::min(window, F - f0);
    const Video y = meas.frames(f0, n);
    // The output's ceiling (the sigmoid-shaped map saturates there): from per-frame FISTA-TV (the
    // warm start's frames when there are some), so a moving bright object is not underestimated
    // as the mean of the frames would; widened below whenever a fit reaches it.
    const Video ws = spec.warm_start_steps > 0 && !spec.warm_start.data.empty() ? spec.warm_start.frames(f0, n) : Video();
    cfg.output_scale = (ws.data.empty() ? output_scale_estimate(be, psf, y) : output_scale_from(ws)) *
                       (cfg.output_kind == 0 ? 1.f : 1.f / 1.5f);
    if (resume && f0 == start && resume->output_scale > 0) cfg.output_scale = resume->output_scale;
    Video w = spec.weights.data.empty() ? Video() : spec.weights.frames(f0, n);
    // Validation: a random spec.holdout of the (unsaturated) measurement values is left out of
    // the training loss; the parameters where their loss was lowest are the result.
    Video held;
    if (spec.holdout > 0) {
      held = Video(y.shape);
      if (w.data.empty()) w = Video(y.shape, 1.f);
      Rng rng(cfg.seed * 1000003ull + uint64_t(f0) + 17);
      for (size_t i = 0; i < held.data.size(); ++i)
        if (rng.uniform() < spec.holdout && w.data[i] != 0.f) held.data[i] = 1.f, w.data[i] = 0.f;
    }
    for (int attempt = 0;; ++attempt) {
    const bool resuming = resume && f0 == start && attempt == 0;
    // The warm start first: fitted to the FISTA-TV frames in the image domain (a delta PSF), its
    // ceiling widened until its fit stays below it.
    std::vector<float> warm;
    if (spec.warm_start_steps > 0 && !ws.data.empty() && !resuming) {
      Video delta(Shape{1, s.channels, s.height, s.width});
      for (int c = 0; c < s.channels; ++c) delta.at(0, c, s.height / 2, s.width / 2) = 1.f;
      for (int widen = 0;; ++widen) {
        InrConfig pc = cfg;
        pc.iterations = spec.warm_start_steps;
        pc.tv = 0;  // its target, FISTA-TV's frames, carries the prior already
        Inr pre(be, delta, ws, pc);
        {  // the same drive loop and guard, towards the warm start's frames
          const std::string label = "inr warm start " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1);
          const Progress pp(obs, label, pc.iterations);
          InrDriven pd{pre, pc};
          DriveHooks wh;
          wh.loss_every = std::max(1, pc.iterations / 5);
          wh.on_step = [&](int it, double loss) { pp.step(it, loss); };
          wh.on_rollback = [&](const std::string& what) { obs.note(what); };
          wh.loss_name = "loss", wh.halved = "learning rates";
          wh.stop = [&] { return obs.stopped(); };
          drive(pd, label, std::numeric_limits<double>::infinity(), guard, wh);
          if (obs.stopped())
            throw Error(ErrorKind::Interrupted, "interrupted in the INR's warm start of frames " + std::to_string(f0) + "-" +
                                                    std::to_string(f0 + n - 1) + " (" + std::to_string(pre.iteration()) + " of " +
                                                    std::to_string(pc.iterations) + " steps), before " +
                                                    (f0 > 0 || resume ? "the window's first step" : "the INR's first step") +
                                                    ": the last checkpoint (if any) is where a resume starts; rerun or resume it");
        }
        const double at = cfg.output_kind == 0 ? at_ceiling(pre.render(), cfg.output_scale) : 0;
        if (at <= kCeilingFraction || widen >= kMaxWidenings) {
          warm = pre.rendered_values();
          break;
        }
        obs.note("inr: " + num(100 * at, 3) + "% of the warm start's values reached the output ceiling " + num(cfg.output_scale, 4) +
                 ": widening it to " + num(cfg.output_scale * kWidening, 4));
        cfg.output_scale *= kWidening;
      }
    }
    Inr inr(be, psf, y, cfg, w);
    // The data term 1/2 ||A x - y||^2 of rendered frames of this window over the values in the
    // loss, as the baselines report it.
    DiffuserModel A(be, psf, n);
    auto window_residual = [&](const Video& r) {
      auto xb = be.alloc(r.data.size()), ab = be.alloc(r.data.size());
      be.upload(*xb, r.data.data());
      A.apply(*xb, *ab);
      std::vector<float> ax(r.data.size());
      be.download(*ab, ax.data());
      double sum = 0;
      for (size_t i = 0; i < ax.size(); ++i)
        if (w.data.empty() || w.data[i] != 0.f) sum += 0.5 * double(ax[i] - y.data[i]) * (ax[i] - y.data[i]);
      return sum;
    };
    if (!held.data.empty()) inr.set_holdout(held);
    if (!warm.empty()) inr.set_parameter_values(warm);
    res.parameters = inr.parameters();
    // The divergence guard's best loss; on resume, the state and the guard's best from the checkpoint.
    double best0 = std::numeric_limits<double>::infinity();
    if (resuming) {
      inr.restore(resume->state);
      best0 = resume->best_loss;
      last_checkpoint_it = inr.iteration();
    }
    // The plateau test: the step at which the checked loss last fell by spec.plateau_tol.
    double plateau_best = std::numeric_limits<double>::infinity();
    int plateau_step = 0;
    if (resuming) plateau_best = resume->plateau_best, plateau_step = resume->plateau_step;
    // The validation state: the lowest held-out loss so far, its step and parameters.
    double held_best = std::numeric_limits<double>::infinity();
    int held_step = 0;
    std::vector<float> held_params;
    if (resuming) held_best = resume->holdout_best, held_step = resume->holdout_step, held_params = resume->holdout_params;
    // Every 60th of the schedule, on the guard's check steps (multiples of its interval), so a
    // resumed run validates where an uninterrupted one does.
    const int held_every = std::max(guard.check_every, (cfg.iterations / 60) / guard.check_every * guard.check_every);
    double last_loss = -1;  // of the last check, which is always the last step's
    const std::string label = "inr frames " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1);
    std::optional<Progress> progress;
    progress.emplace(obs, label, cfg.iterations);
    // The drive loop (recon/drive.hpp): the guard checks at fixed steps, so an interrupted and
    // resumed run checks (and rolls back) exactly where an uninterrupted one does; checkpoints,
    // validation and the early stops happen at those steps, after each advance.
    InrDriven driven{inr, cfg};
    DriveHooks dh;
    dh.loss_every = std::max(1, cfg.iterations / 20);
    dh.on_step = [&](int it, double loss) { progress->step(it, loss); };
    dh.on_rollback = [&](const std::string& what) { obs.note(what); };
    dh.loss_name = "loss", dh.halved = "learning rates";
    dh.settings = [&] {
      return "lower lr_object (now " + num(cfg.lr_object * inr.lr_scale()) + ") and lr_motion (now " +
             num(cfg.lr_motion * inr.lr_scale()) + ")";
    };
    Driver<InrDriven> d(driven, label, best0, guard, dh, res.rollbacks);
    // What a checkpoint holds besides the window's state.
    auto checkpoint = [&](const InrState& st) {
      InrCheckpoint c;
      c.window_f0 = f0, c.steps_done = res.steps, c.rollbacks = d.rollbacks(), c.best_loss = d.best();
      c.plateau_best = plateau_best, c.plateau_step = plateau_step;
      c.holdout_best = held_best, c.holdout_step = held_step, c.holdout_params = held_params;
      c.residual = res.residual, c.state = st, c.history = res.history, c.output_scale = cfg.output_scale;
      c.seconds = seconds_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      c.rec.assign(res.rec.data.begin(), res.rec.data.begin() + long(size_t(f0) * s.channels * s.plane()));
      c.motion.assign(res.motion.data.begin(), res.motion.data.begin() + long(size_t(f0) * 2 * s.plane()));
      hooks.checkpoint(std::move(c));
    };
    while (d.advance()) {
      const int it = inr.iteration();
      const bool check = d.checked() || d.rolled_back();
      if (hooks.observe && hooks.observe_every > 0 && (it % hooks.observe_every == 0 || inr.done())) hooks.observe(it, inr, f0);
      const bool stop = obs.stopped();
      const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count();
      const bool save = hooks.checkpoint && check && !inr.done() &&
                        (hooks.checkpoint_every > 0 ? it - last_checkpoint_it >= hooks.checkpoint_every
                                                    : hooks.checkpoint_every < 0 && since >= hooks.checkpoint_seconds);
      bool plateau = false, held_stop = false;
      if (d.checked()) {
        const double loss = d.loss();
        last_loss = loss;
        // The part of the loss the model can still remove: above the noise floor (a fit that
        // reaches the floor has nothing left to gain).
        const double excess = std::max(loss - spec.noise_floor, 0.0);
        if (excess < plateau_best * (1 - spec.plateau_tol)) plateau_best = excess, plateau_step = it;
        plateau = spec.patience > 0 && it - plateau_step >= spec.patience && !inr.done();
        if (!held.data.empty() && (it % held_every == 0 || inr.done())) {
          const double hl = inr.holdout_loss();
          if (hl < held_best) held_best = hl, held_step = it, held_params = inr.rendered_values();
          held_stop = it - held_step >= std::max(1, int(spec.holdout_patience * cfg.iterations)) && !inr.done();
        }
        if (d.shown() && spec.history) {  // the rendered window's residual (and quality), its loss as the objective
          LossPoint p;
          p.batch = res.windows, p.iteration = it, p.objective = loss;
          const Video r = inr.render();
          p.data_residual = window_residual(r);
          if (!spec.truth.data.empty()) score(p, spec.truth.frames(f0, n), r);
          p.seconds = seconds_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          res.history.push_back(p);
        }
      }
      // A checkpoint holds the last checked state: resuming replays the steps after it. Never at
      // a step where the window stops early: a run resumed from there would take the steps after
      // it before testing again, and stop later than the uninterrupted one (an interrupt there
      // lets the window end; the next window's first step honours it).
      const bool early = plateau || held_stop;
      if ((save || stop) && !early) {
        if (hooks.checkpoint) checkpoint(d.good());
        last_checkpoint = std::chrono::steady_clock::now();
        last_checkpoint_it = it;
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
      if (plateau) {
        ++res.early_stops;
        progress->step(it, last_loss);
        obs.note("inr: the loss" + std::string(spec.noise_floor > 0 ? " above the noise floor" : "") + " has not fallen by " +
                 num(100 * spec.plateau_tol) + "% since step " + std::to_string(plateau_step) + ": stopping at step " +
                 std::to_string(it) + " of " + std::to_string(cfg.iterations));
        break;
      }
      if (held_stop) {
        ++res.early_stops;
        obs.note("inr: the held-out loss has not fallen since step " + std::to_string(held_step) + ": stopping at step " +
                 std::to_string(it) + " of " + std::to_string(cfg.iterations));
        break;
      }
    }
    res.rollbacks = d.rollbacks();
    progress.reset();
    if (!held_params.empty() && held_step != inr.iteration()) {
      inr.set_parameter_values(held_params);
      obs.note("inr: frames " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1) + " from step " +
               std::to_string(held_step) + ", where the held-out loss was lowest");
    }
    res.held_out_step = held_step;
    res.final_loss = last_loss;
    res.steps += inr.iteration();
    const Video r = inr.render();
    // A fit that reaches the ceiling is clipped there (a flat, textureless object): widen and fit
    // the window again (rare once the ceiling comes from per-frame FISTA-TV).
    if (const double at = cfg.output_kind == 0 ? at_ceiling(r, cfg.output_scale) : 0; at > kCeilingFraction) {
      if (attempt < kMaxWidenings) {
        obs.note("inr: " + num(100 * at, 3) + "% of the values of frames " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1) +
                 " are at the output ceiling " + num(cfg.output_scale, 4) + ": widening it to " +
                 num(cfg.output_scale * kWidening, 4) + " and fitting the window again");
        cfg.output_scale *= kWidening;
        continue;
      }
      obs.note("inr: " + num(100 * at, 3) + "% of the values of frames " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1) +
               " are still at the output ceiling after " + std::to_string(kMaxWidenings) + " widenings");
    }
    res.ceiling_fraction = std::max(res.ceiling_fraction, cfg.output_kind == 0 ? at_ceiling(r, cfg.output_scale) : 0.0);
    std::copy(r.data.begin(), r.data.end(), res.rec.plane(f0, 0));
    res.residual += window_residual(r);
    // The Motion MLP's field at every pixel centre, in pixels (canonical: inr/motion_field.hpp).
    std::vector<float> xy(2 * s.plane());
    for (int py = 0; py < s.height; ++py)
      for (int px = 0; px < s.width; ++px) {
        xy[2 * (size_t(py) * s.width + px)] = float(2 * px + 1) / float(s.width) - 1.f;
        xy[2 * (size_t(py) * s.width + px) + 1] = float(2 * py + 1) / float(s.height) - 1.f;
      }
    for (int f = 0; f < n; ++f) {
      const std::vector<float> d = inr.displacement(xy, f);
      float *mx = res.motion.plane(f0 + f, 0), *my = res.motion.plane(f0 + f, 1);
      for (size_t i = 0; i < s.plane(); ++i) mx[i] = d[2 * i] * float(s.width) / 2.f, my[i] = d[2 * i + 1] * float(s.height) / 2.f;
    }
    res.parameter_values = inr.parameter_values();
    res.config = cfg;
    break;
    }  // attempts
  }
  res.seconds = seconds_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.seconds_per_step = res.steps > 0 ? res.seconds / res.steps : 0;
  return res;
}

}  // namespace stinr::pipeline
