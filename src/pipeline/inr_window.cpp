#include "pipeline/inr_window.hpp"

#include <algorithm>
#include <limits>
#include <optional>

#include "core/format.hpp"
#include "inr/output_range.hpp"
#include "pipeline/baselines.hpp"
#include "pipeline/history.hpp"
#include "pipeline/inr_driven.hpp"
#include "recon/drive.hpp"

namespace stinr::pipeline {
namespace {

// One window's fit: each attempt builds the INR (after its warm start), drives it and keeps its
// frames unless they reached the output ceiling, which widens it for the next attempt.
class WindowFit {
 public:
  WindowFit(const WindowInputs& in, const Video& y, int index, int f0, InrConfig& cfg, RunState& st)
      : in_(in), spec_(in.spec), y_(y), index_(index), f0_(f0), n_(y.shape.frames), cfg_(cfg), st_(st),
        frames_(std::to_string(f0) + "-" + std::to_string(f0 + n_ - 1)) {
    // The output's ceiling (the sigmoid-shaped map saturates there): from per-frame FISTA-TV
    // (the warm start's frames when there are some), so a moving bright object is not
    // underestimated as the mean of the frames would; widened whenever a fit reaches it.
    // (the spec's frames are the measurements': from frame_offset of the video)
    const int local = f0 - spec_.frame_offset;
    if (spec_.warm_start_steps > 0 && !spec_.warm_start.data.empty()) ws_ = spec_.warm_start.frames(local, n_);
    if (!spec_.weights.data.empty()) w_ = spec_.weights.frames(local, n_);
    warm_ = spec_.warm_start_steps > 0 && (!ws_.data.empty() || spec_.warm_start_st);
    if (warm_ && ws_.data.empty()) w_all_ = w_;  // the warm start sees every value, as FISTA-TV's does
    // Validation: a random spec.holdout of the (unsaturated) measurement values is left out of
    // the training loss; the parameters where their loss was lowest are the result.
    held_ = hold_out(w_, y.shape, spec_.holdout, cfg.seed, f0);
  }

  void run(const InrCheckpoint* resume) {
    // Space-time TV over this window's own measurements (not needed again by a resumed window
    // that kept its output range: its warm start ran before the checkpoint).
    if (warm_ && ws_.data.empty() && !(resume && resume->output_scale > 0)) {
      in_.obs.note("inr: frames " + frames_ + ": the warm start's frames by space-time TV (tv " + num(spec_.warm_start_st->tv, 3) +
                   ", tv_time " + num(spec_.warm_start_st->tv_time, 3) + ")");
      ws_ = warm_start_frames(in_.be, in_.psf, y_, 0, w_all_, in_.obs, WarmStartSt{*spec_.warm_start_st, 0, 0});
    }
    cfg_.output_scale = (ws_.data.empty() ? output_scale_estimate(in_.be, in_.psf, y_) : output_scale_from(ws_)) *
                        (cfg_.output_kind == kOutputSigmoid ? 1.f : 1.f / 1.5f);
    if (resume && resume->output_scale > 0) cfg_.output_scale = resume->output_scale;
    if (resume) window_rollbacks_ = resume->window_rollbacks;
    for (int attempt = 0;; ++attempt)
      if (attempt_fit(attempt == 0 ? resume : nullptr, attempt)) return;
  }

 private:
  // One fit; false when it reached the ceiling and is to be fitted again with a wider one.
  bool attempt_fit(const InrCheckpoint* resume, int attempt) {
    InrResult& res = st_.res;
    std::vector<float> warm;
    if (spec_.warm_start_steps > 0 && !ws_.data.empty() && !resume)
      warm = warm_start_fit(in_.be, cfg_, ws_, spec_.warm_start_steps, f0_, in_.hooks.resume != nullptr, in_.guard, in_.obs);
    // (a resumed window's warm start ran before its checkpoint)
    res.warm_start_steps = warm_ ? spec_.warm_start_steps : 0;
    Inr inr(in_.be, in_.psf, y_, cfg_, w_);
    WindowResidual window_residual(in_.be, in_.psf, y_, w_);
    if (!held_.data.empty()) inr.set_holdout(held_);
    if (!warm.empty()) inr.set_parameter_values(warm);
    res.parameters = inr.parameters();
    drive(inr, window_residual, resume);
    if (!validation_.params.empty() && validation_.step != inr.iteration()) {
      inr.set_parameter_values(validation_.params);
      in_.obs.note("inr: frames " + frames_ + " from step " + std::to_string(validation_.step) + ", where the held-out loss was lowest");
    }
    res.held_out_step = validation_.step;
    res.final_loss = last_loss_;
    res.steps += inr.iteration();
    const Video r = inr.render();
    // A fit that reaches the ceiling is clipped there (a flat, textureless object): widen and
    // fit the window again (rare once the ceiling comes from per-frame FISTA-TV).
    const double at = cfg_.output_kind == kOutputSigmoid ? at_ceiling(r, cfg_.output_scale) : 0;
    if (at > kCeilingFraction) {
      if (attempt < kMaxWidenings) {
        in_.obs.note("inr: " + num(100 * at, 3) + "% of the values of frames " + frames_ + " are at the output ceiling " +
                     num(cfg_.output_scale, 4) + ": widening it to " + num(cfg_.output_scale * kWidening, 4) +
                     " and fitting the window again");
        cfg_.output_scale *= kWidening;
        return false;
      }
      in_.obs.note("inr: " + num(100 * at, 3) + "% of the values of frames " + frames_ + " are still at the output ceiling after " +
                   std::to_string(kMaxWidenings) + " widenings");
    }
    res.ceiling_fraction = std::max(res.ceiling_fraction, at);
    WindowOutput part;
    part.index = index_, part.f0 = f0_, part.rec = r, part.steps = inr.iteration();
    part.frame_residual = window_residual.per_frame(r);
    if (cfg_.motion) {
      part.motion = Video(Shape{n_, 2, r.shape.height, r.shape.width});
      window_motion(inr, 0, n_, part.motion);
    }
    res.parts.push_back(std::move(part));
    res.parameter_values = inr.parameter_values();
    res.config = cfg_;
    return true;
  }

  // The drive loop (recon/drive.hpp): the guard checks at fixed steps, so an interrupted and
  // resumed run checks (and rolls back) exactly where an uninterrupted one does; checkpoints,
  // validation and the early stops happen at those steps, after each advance. Ends at the last
  // step or an early stop; an interrupt throws InrInterrupted.
  void drive(Inr& inr, WindowResidual& window_residual, const InrCheckpoint* resume) {
    // The divergence guard's best loss, the stops' state; on resume, all from the checkpoint.
    double best0 = std::numeric_limits<double>::infinity();
    plateau_ = {}, validation_ = {}, last_loss_ = -1;  // the last loss is the last check's, always the last step's
    if (resume) {
      inr.restore(resume->state);
      best0 = resume->best_loss;
      st_.checkpoints.last_it = inr.iteration();
      plateau_.best = resume->plateau_best, plateau_.step = resume->plateau_step;
      validation_.best = resume->holdout_best, validation_.step = resume->holdout_step, validation_.params = resume->holdout_params;
    }
    // Every 60th of the schedule, on the guard's check steps (multiples of its interval), so a
    // resumed run validates where an uninterrupted one does.
    const int check_every = in_.guard.check_every;
    held_every_ = std::max(check_every, (cfg_.iterations / 60) / check_every * check_every);
    const std::string label = "inr frames " + frames_;
    std::optional<Progress> progress;
    progress.emplace(in_.obs, label, cfg_.iterations);
    InrDriven driven{inr, cfg_};
    DriveHooks drive_hooks;
    drive_hooks.loss_every = std::max(1, cfg_.iterations / 20);
    drive_hooks.on_step = [&](int it, double loss) { progress->step(it, loss); };
    drive_hooks.on_rollback = [&](const std::string& what) { in_.obs.note(what); };
    drive_hooks.loss_name = "loss", drive_hooks.halved = "learning rates";
    drive_hooks.settings = [&] {
      return "lower lr_object (now " + num(cfg_.lr_object * inr.lr_scale()) + ") and lr_motion (now " +
             num(cfg_.lr_motion * inr.lr_scale()) + ")";
    };
    // The guard's budget of rollbacks is the window's own (so a shard's windows fit as in one run).
    rollbacks_before_ = st_.res.rollbacks - window_rollbacks_;
    Driver<InrDriven> d(driven, label, best0, in_.guard, drive_hooks, window_rollbacks_);
    while (d.advance())
      if (after_step(inr, d, window_residual, progress)) break;
    window_rollbacks_ = d.rollbacks();
    st_.res.rollbacks = rollbacks_before_ + window_rollbacks_;
    progress.reset();
  }

  // What happens after a step: the observer's hook, the stops' tests and the history on checked
  // steps, a checkpoint when due, an interrupt. True when the window stops early.
  bool after_step(Inr& inr, Driver<InrDriven>& d, WindowResidual& window_residual, std::optional<Progress>& progress) {
    const InrHooks& hooks = in_.hooks;
    const int it = inr.iteration();
    const bool check = d.checked() || d.rolled_back();
    if (hooks.observe && hooks.observe_every > 0 && (it % hooks.observe_every == 0 || inr.done())) hooks.observe(it, inr, f0_);
    const bool stop = in_.obs.stopped();
    const bool save = hooks.checkpoint && check && !inr.done() &&
                      st_.checkpoints.due(it, hooks.checkpoint_every, hooks.checkpoint_seconds);
    bool plateaued = false, validated = false;
    validation_.last = std::numeric_limits<double>::quiet_NaN();  // set where this step validates
    if (d.checked()) {
      const double loss = d.loss();
      last_loss_ = loss;
      plateaued = plateau_.test(it, loss, spec_.noise_floor, spec_.plateau_tol, spec_.patience, inr.done());
      if (!held_.data.empty() && (it % held_every_ == 0 || inr.done()))
        validated = validation_.test(inr, it, int(spec_.holdout_patience * cfg_.iterations), inr.done());
      if (spec_.history) {  // every checked step's loss; the rendered residual (and quality) at the shown ones
        if (d.shown()) record(inr, it, loss, window_residual);
        else record_loss(it, loss);
      }
    }
    // A checkpoint holds the last checked state: resuming replays the steps after it. Never at
    // a step where the window stops early: a run resumed from there would take the steps after
    // it before testing again, and stop later than the uninterrupted one (an interrupt there
    // lets the window end; the next window's first step honours it).
    const bool early = plateaued || validated;
    if ((save || stop) && !early) {
      if (hooks.checkpoint) hooks.checkpoint(checkpoint(d));
      st_.checkpoints.reset(it);
    }
    if (stop && !early) interrupt(inr, d, progress);
    if (plateaued) {
      ++st_.res.early_stops;
      progress->step(it, last_loss_);
      in_.obs.note("inr: the loss" + std::string(spec_.noise_floor > 0 ? " above the noise floor" : "") + " has not fallen by " +
                   num(100 * spec_.plateau_tol) + "% since step " + std::to_string(plateau_.step) + ": stopping at step " +
                   std::to_string(it) + " of " + std::to_string(cfg_.iterations));
    } else if (validated) {
      ++st_.res.early_stops;
      in_.obs.note("inr: the held-out loss has not fallen since step " + std::to_string(validation_.step) + ": stopping at step " +
                   std::to_string(it) + " of " + std::to_string(cfg_.iterations));
    }
    return early;
  }

  // The history's point: the rendered window's residual (and quality), its loss as the objective.
  void record(Inr& inr, int it, double loss, WindowResidual& window_residual) {
    LossPoint p;
    p.batch = index_, p.iteration = it, p.objective = loss, p.held_out = validation_.last;
    const Video r = inr.render();
    p.data_residual = window_residual(r);
    if (!spec_.truth.data.empty()) score(p, spec_.truth.frames(f0_ - spec_.frame_offset, n_), r);
    p.seconds = st_.elapsed();
    st_.res.history.push_back(p);
  }

  // A checked step's loss alone (its residual unrendered: NaN, an empty cell in loss.csv).
  void record_loss(int it, double loss) {
    LossPoint p;
    p.batch = index_, p.iteration = it, p.objective = loss, p.held_out = validation_.last;
    p.data_residual = std::numeric_limits<double>::quiet_NaN();
    p.seconds = st_.elapsed();
    st_.res.history.push_back(p);
  }

  // What a checkpoint holds: the last checked state, the stops' and guard's state, and the run so far.
  InrCheckpoint checkpoint(const Driver<InrDriven>& d) const {
    const InrResult& res = st_.res;
    InrCheckpoint c;
    c.window_f0 = f0_, c.steps_done = res.steps, c.best_loss = d.best();
    c.rollbacks = rollbacks_before_ + d.rollbacks(), c.window_rollbacks = d.rollbacks();
    c.plateau_best = plateau_.best, c.plateau_step = plateau_.step;
    c.holdout_best = validation_.best, c.holdout_step = validation_.step, c.holdout_params = validation_.params;
    c.state = d.good(), c.history = res.history, c.output_scale = cfg_.output_scale;
    c.seconds = st_.elapsed();
    for (const WindowOutput& p : res.parts) {
      c.rec.insert(c.rec.end(), p.rec.data.begin(), p.rec.data.end());
      c.motion.insert(c.motion.end(), p.motion.data.begin(), p.motion.data.end());
      c.window_steps.push_back(p.steps);
      c.frame_residuals.insert(c.frame_residuals.end(), p.frame_residual.begin(), p.frame_residual.end());
    }
    return c;
  }

  // Stops at the last checked state with this window's frames so far (later ones stay 0).
  [[noreturn]] void interrupt(Inr& inr, Driver<InrDriven>& d, std::optional<Progress>& progress) {
    InrResult& res = st_.res;
    progress.reset();
    inr.restore(d.good());
    if (res.rec.data.empty()) res.rec = Video(res.rec.shape);  // a shard's: the frames so far only
    for (const WindowOutput& p : res.parts) std::copy(p.rec.data.begin(), p.rec.data.end(), res.rec.plane(p.f0, 0));
    const Video r = inr.render();
    std::copy(r.data.begin(), r.data.end(), res.rec.plane(f0_, 0));
    res.config = cfg_;
    res.rollbacks = rollbacks_before_ + d.rollbacks();
    throw InrInterrupted{std::move(res), d.good().k, f0_};
  }

  const WindowInputs& in_;
  const InrSpec& spec_;
  const Video& y_;
  const int index_, f0_, n_;
  InrConfig& cfg_;
  RunState& st_;
  const std::string frames_;
  Video ws_, w_, held_;
  bool warm_ = false;  // a warm start before the fit (ws_ made in run() for space-time TV)
  Video w_all_;        // the weights before values were held out (the space-time warm start's)
  PlateauStop plateau_;
  ValidationStop validation_;
  double last_loss_ = -1;
  int held_every_ = 1;
  int window_rollbacks_ = 0, rollbacks_before_ = 0;  // this window's, and the run's before it
};

}  // namespace

void fit_window(const WindowInputs& in, const Video& y, int index, int f0, const InrCheckpoint* resume, InrConfig& cfg,
                RunState& st) {
  WindowFit(in, y, index, f0, cfg, st).run(resume);
}

}  // namespace stinr::pipeline
