#include "inr_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "baselines.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "inr/motion_field.hpp"
#include "io/image_io.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "core/format.hpp"
#include "recon/diffuser_model.hpp"

namespace stinr::cli {
namespace {

// The output activation's maximum: 1.5 x the 99.9th percentile of a quick FISTA-TV
// reconstruction of the averaged measurements (50 iterations), so the object fits the
// activation's range whatever the data's scale.
float estimate_scale(Backend& be, const Video& psf, const Video& meas) {
  BaselineSpec s;
  s.method = "fista-avg";
  s.iters = 50;
  s.tv = 1e-3f;
  s.progress = false;
  const BaselineResult r = run_baseline(be, psf, meas, s);
  return output_scale_from(r.rec.frames(0, 1));  // every frame of it is the same image
}

}  // namespace

InrConfig resolve_inr_config(const InrSpec& spec, int frames) {
  // auto before the data is read (options are checked first): the small preset stands in.
  InrConfig cfg = spec.base ? *spec.base : inr_preset(spec.preset == "auto" ? "small" : spec.preset);
  if (spec.motion) cfg.motion = *spec.motion;
  check_in("--iters", spec.iters, {1, 1e7});
  check_in("--frames-per-step", spec.frames_per_step, {1, double(std::max(1, frames))});
  check_in("--lr-object", spec.lr_object, {0, 1, true});
  check_in("--lr-motion", spec.lr_motion, {0, 1, true});
  check_in("--lr-decay", spec.lr_decay, {0, 1, true});
  check_in("--ema", spec.ema, {0, 1, false, true});
  check_in("--coarse-to-fine", spec.coarse_to_fine, {0, 1});
  check_in("--t-levels", spec.t_levels, {0, 24});
  check_in("--motion-xy-levels", spec.motion_xy_levels, {0, 24});
  if (spec.enc_max_freq) {
    const int f = *spec.enc_max_freq;
    if (f < 1 || (f & (f - 1)) != 0 || f > (1 << 23))
      bad_input("--enc-max-freq " + std::to_string(f) + origin("--enc-max-freq") +
                ": must be a power of 2 from 1 to 2^23 (cycles across the image)");
    cfg.enc_levels = int(std::lround(std::log2(double(f)))) + 1;
  }
  if (spec.iters) cfg.iterations = *spec.iters;
  if (spec.frames_per_step) cfg.frames_per_step = *spec.frames_per_step;
  cfg.seed = spec.seed;
  if (spec.lr_object) cfg.lr_object = *spec.lr_object;
  if (spec.lr_motion) cfg.lr_motion = *spec.lr_motion;
  if (spec.lr_decay) cfg.lr_decay = *spec.lr_decay;
  if (spec.ema) cfg.ema = *spec.ema;
  if (spec.t_levels) cfg.t_levels = *spec.t_levels;
  if (spec.motion_xy_levels) cfg.motion_xy_levels = *spec.motion_xy_levels;
  if (spec.coarse_to_fine) cfg.coarse_to_fine = *spec.coarse_to_fine;
  if (spec.output) {
    if (*spec.output == "sigmoid") cfg.output_kind = 0;
    else if (*spec.output == "relu") cfg.output_kind = 1;
    else if (*spec.output == "squareplus") cfg.output_kind = 2;
    else bad_input("--output '" + *spec.output + "'" + origin("--output") + ": expected sigmoid, relu or squareplus");
  }
  return cfg;
}

void apply_plan(Backend& be, const Video& psf, const Video& meas, const Plan& plan, std::optional<double> holdout,
                std::optional<int> warm_start_steps, InrSpec& spec) {
  spec.base = plan_config(plan);
  spec.holdout = holdout.value_or(plan.holdout);
  spec.warm_start_steps = warm_start_steps.value_or(plan.warm_start_steps);
  if (spec.warm_start_steps > 0) spec.warm_start = warm_start_frames(be, psf, meas, plan.warm_start_tv, spec.weights);
}

Video warm_start_frames(Backend& be, const Video& psf, const Video& meas, float tv, const Video& weights) {
  BaselineSpec ws;
  ws.method = "fista", ws.iters = 200, ws.window = 0, ws.progress = false;
  ws.tv = tv, ws.weights = weights;
  Video x = run_baseline(be, psf, meas, ws).rec;
  for (float& v : x.data) v = std::max(v, 0.f);
  return x;
}

InrResult run_inr(Backend& be, const Video& psf, const Video& meas, const InrSpec& spec, const InrHooks& hooks,
                  const DivergenceGuard& guard) {
  InrConfig cfg = resolve_inr_config(spec, meas.shape.frames);
  if (meas.shape.height < kInrMinSide || meas.shape.width < kInrMinSide)
    bad_input("the INR needs frames of at least " + std::to_string(kInrMinSide) + "x" + std::to_string(kInrMinSide) +
              " pixels, got " + std::to_string(meas.shape.height) + "x" + std::to_string(meas.shape.width));
  const Shape& s = meas.shape;
  const int F = s.frames, window = spec.window > 0 ? std::min(spec.window, F) : F;
  {  // The memory budget, before anything is allocated: the INR's buffers on the backend's memory.
    Shape w = s;
    w.frames = window;
    const double need = double(inr_memory_bytes(w, cfg)), have = double(be.memory_bytes());
    if (have > 0 && need > 0.9 * have) {
      auto mib = [](double b) { return num(b / (1 << 20), 4) + " MiB"; };
      std::string fits;  // what would fit: a smaller preset, more downsampling
      for (const char* p : {"medium", "small", "tiny"}) {
        InrConfig c = inr_preset(p);
        c.enc_levels = cfg.enc_levels, c.t_levels = cfg.t_levels, c.motion_xy_levels = cfg.motion_xy_levels, c.ema = cfg.ema;
        const double b = double(inr_memory_bytes(w, c));
        if (b <= 0.9 * have && b < need) {
          fits = "--preset " + std::string(p) + " (about " + mib(b) + ")";
          break;
        }
      }
      for (int d = 2; d <= 16; d *= 2) {
        Shape ws = w;
        ws.height /= d, ws.width /= d;
        if (ws.height < kInrMinSide || ws.width < kInrMinSide) break;
        const double b = double(inr_memory_bytes(ws, cfg));
        if (b <= 0.9 * have) {
          fits += (fits.empty() ? "" : ", or ") + std::to_string(d) + "x more downsampling (--downsample; about " + mib(b) + ")";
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
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto last_checkpoint = t0;
  int last_checkpoint_it = 0;
  for (int f0 = start; f0 < F; f0 += window, ++res.windows) {
    const int n = std::min(window, F - f0);
    const Video y = meas.frames(f0, n);
    // The sigmoid-shaped output saturates: give it headroom above the estimate.
    cfg.output_scale = estimate_scale(be, psf, y) * (cfg.output_kind == 0 ? 1.f : 1.f / 1.5f);
    Video w = spec.weights.data.empty() ? Video() : spec.weights.frames(f0, n);
    // Validation: a random spec.holdout of the (unsaturated) measurement values is left out of
    // the training loss; the parameters where their loss was lowest are the result.
    Video held;
    if (spec.holdout > 0) {
      held = Video(y.shape);
      if (w.data.empty()) w = Video(y.shape, 1.f);
      Rng rng(spec.seed * 1000003ull + uint64_t(f0) + 17);
      for (size_t i = 0; i < held.data.size(); ++i)
        if (rng.uniform() < spec.holdout && w.data[i] != 0.f) held.data[i] = 1.f, w.data[i] = 0.f;
    }
    Inr inr(be, psf, y, cfg, w);
    if (!held.data.empty()) inr.set_holdout(held);
    if (spec.warm_start_steps > 0 && !spec.warm_start.data.empty() && !(resume && f0 == start)) {
      Video delta(Shape{1, s.channels, s.height, s.width});
      for (int c = 0; c < s.channels; ++c) delta.at(0, c, s.height / 2, s.width / 2) = 1.f;
      InrConfig pc = cfg;
      pc.iterations = spec.warm_start_steps;
      Inr pre(be, delta, spec.warm_start.frames(f0, n), pc);
      std::unique_ptr<Progress> pp;
      if (spec.progress)
        pp = std::make_unique<Progress>("inr warm start " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1), pc.iterations,
                                        std::max(1, pc.iterations / 5));
      while (!pre.done()) {
        pre.step();
        if (pp && (pre.iteration() % std::max(1, pc.iterations / 5) == 0 || pre.done())) pp->update(pre.iteration(), pre.loss());
      }
      if (pp) pp->finish();
      inr.set_parameter_values(pre.parameter_values());
    }
    res.parameters = inr.parameters();
    // The divergence guard: the last state whose loss was finite and not exploding.
    double best = std::numeric_limits<double>::infinity();
    if (resume && f0 == start) {
      inr.restore(resume->state);
      best = resume->best_loss;
      last_checkpoint_it = inr.iteration();
    }
    InrState good = inr.state();
    // The plateau test: the step at which the checked loss last fell by spec.plateau_tol.
    double plateau_best = std::numeric_limits<double>::infinity();
    int plateau_step = 0;
    if (resume && f0 == start) plateau_best = resume->plateau_best, plateau_step = resume->plateau_step;
    bool plateau = false;
    // The validation state: the lowest held-out loss so far, its step and parameters.
    double held_best = std::numeric_limits<double>::infinity();
    int held_step = 0;
    std::vector<float> held_params;
    if (resume && f0 == start) held_best = resume->holdout_best, held_step = resume->holdout_step, held_params = resume->holdout_params;
    bool held_stop = false;
    // Every 60th of the schedule, on the guard's check steps (multiples of its interval), so a
    // resumed run validates where an uninterrupted one does.
    const int held_every = std::max(guard.check_every, (cfg.iterations / 60) / guard.check_every * guard.check_every);
    double last_loss = -1;  // of the last check, which is always the last step's
    std::unique_ptr<Progress> progress;
    if (spec.progress)
      progress = std::make_unique<Progress>("inr frames " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1),
                                            cfg.iterations, std::max(1, cfg.iterations / 10));
    const int loss_every = std::max(1, cfg.iterations / 20);
    // What a checkpoint holds besides the window's state.
    auto checkpoint = [&](const InrState& st) {
      InrCheckpoint c;
      c.window_f0 = f0, c.steps_done = res.steps, c.rollbacks = res.rollbacks, c.best_loss = best;
      c.plateau_best = plateau_best, c.plateau_step = plateau_step;
      c.holdout_best = held_best, c.holdout_step = held_step, c.holdout_params = held_params;
      c.residual = res.residual, c.state = st;
      c.rec.assign(res.rec.data.begin(), res.rec.data.begin() + long(size_t(f0) * s.channels * s.plane()));
      c.motion.assign(res.motion.data.begin(), res.motion.data.begin() + long(size_t(f0) * 2 * s.plane()));
      hooks.checkpoint(std::move(c));
    };
    while (!inr.done()) {
      inr.step();
      const int it = inr.iteration();
      const bool show = it % loss_every == 0 || inr.done();
      // The guard checks at fixed steps, so an interrupted and resumed run checks (and rolls
      // back) exactly where an uninterrupted one does; checkpoints are taken at those steps.
      const bool check = show || guard.check_at(it);
      if (hooks.observe && hooks.observe_every > 0 && (it % hooks.observe_every == 0 || inr.done())) hooks.observe(it, inr, f0);
      const bool stop = hooks.interrupt && hooks.interrupt->load();
      const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count();
      const bool save = hooks.checkpoint && check && !inr.done() &&
                        (hooks.checkpoint_every > 0 ? it - last_checkpoint_it >= hooks.checkpoint_every
                                                    : hooks.checkpoint_every < 0 && since >= hooks.checkpoint_seconds);
      if (check) {
        const double loss = inr.loss();
        if (guard.diverged(loss, best)) {
          const float cur = inr.lr_scale(), lo = cfg.lr_object * cur, lm = cfg.lr_motion * cur;
          if (res.rollbacks >= guard.max_rollbacks)
            throw Error(ErrorKind::Numerics, "the INR diverged (loss " + num(loss) + " at step " + std::to_string(it) +
                                                 ") after " + std::to_string(res.rollbacks) +
                                                 " rollbacks with halved learning rates; lower --lr-object (now " +
                                                 num(lo) + ") and --lr-motion (now " + num(lm) + ")");
          inr.restore(good);
          inr.set_lr_scale(cur * 0.5f);
          good.lr_scale = cur * 0.5f;  // good is the current state again
          ++res.rollbacks;
          std::fprintf(stderr, "inr: loss %s at step %d%s: back to step %d, learning rates halved to %s (object) and %s (motion)\n",
                       num(loss).c_str(), it, std::isfinite(loss) ? " (exploding)" : "", good.k, num(lo * 0.5f).c_str(),
                       num(lm * 0.5f).c_str());
        } else {
          best = std::min(best, loss);
          good = inr.state();
          last_loss = loss;
          // The part of the loss the model can still remove: above the noise floor (a fit that
          // reaches the floor has nothing left to gain).
          const double excess = std::max(loss - spec.noise_floor, 0.0);
          if (excess < plateau_best * (1 - spec.plateau_tol)) plateau_best = excess, plateau_step = it;
          plateau = spec.patience > 0 && it - plateau_step >= spec.patience && !inr.done();
          if (!held.data.empty() && (it % held_every == 0 || inr.done())) {
            const double hl = inr.holdout_loss();
            if (hl < held_best) held_best = hl, held_step = it, held_params = inr.parameter_values();
            held_stop = it - held_step >= std::max(1, int(spec.holdout_patience * cfg.iterations)) && !inr.done();
          }
        }
        if (progress) progress->update(inr.iteration(), show ? loss : -1);
      } else if (progress) {
        progress->update(it, -1);
      }
      // A checkpoint holds the last checked state: resuming replays the steps after it.
      if (save || stop) {
        if (hooks.checkpoint) checkpoint(good);
        last_checkpoint = std::chrono::steady_clock::now();
        last_checkpoint_it = it;
      }
      if (stop) {
        if (progress) progress->finish();
        inr.restore(good);
        const Video r = inr.render();  // the current frames of this window; later ones stay 0
        std::copy(r.data.begin(), r.data.end(), res.rec.plane(f0, 0));
        res.config = cfg;
        throw InrInterrupted{std::move(res), good.k, f0};
      }
      if (plateau) {
        ++res.early_stops;
        if (progress) progress->update(it, last_loss);
        std::fprintf(stderr, "inr: the loss%s has not fallen by %s%% since step %d: stopping at step %d of %d\n",
                     spec.noise_floor > 0 ? " above the noise floor" : "", num(100 * spec.plateau_tol).c_str(), plateau_step, it,
                     cfg.iterations);
        break;
      }
      if (held_stop) {
        ++res.early_stops;
        std::fprintf(stderr, "inr: the held-out loss has not fallen since step %d: stopping at step %d of %d\n", held_step, it,
                     cfg.iterations);
        break;
      }
    }
    if (progress) progress->finish();
    if (!held_params.empty() && held_step != inr.iteration()) {
      inr.set_parameter_values(held_params);
      std::fprintf(stderr, "inr: frames %d-%d from step %d, where the held-out loss was lowest\n", f0, f0 + n - 1, held_step);
    }
    res.held_out_step = held_step;
    res.final_loss = last_loss;
    res.steps += inr.iteration();
    const Video r = inr.render();
    std::copy(r.data.begin(), r.data.end(), res.rec.plane(f0, 0));
    {  // the data term 1/2 ||A x - y||^2 of the rendered window, as the baselines report it
      DiffuserModel A(be, psf, n);
      auto xb = be.alloc(r.data.size()), ab = be.alloc(r.data.size());
      be.upload(*xb, r.data.data());
      A.apply(*xb, *ab);
      std::vector<float> ax(r.data.size());
      be.download(*ab, ax.data());
      for (size_t i = 0; i < ax.size(); ++i)
        if (w.data.empty() || w.data[i] != 0.f) res.residual += 0.5 * double(ax[i] - y.data[i]) * (ax[i] - y.data[i]);
    }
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
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.seconds_per_step = res.steps > 0 ? res.seconds / res.steps : 0;
  return res;
}

Trajectories trajectories(const InrResult& r) {
  const Shape& s = r.rec.shape;
  Trajectories t;
  const int step = std::max(2, int(std::lround(std::max(s.height, s.width) / 16.0)));
  for (int y = step / 2; y < s.height; y += step)
    for (int x = step / 2; x < s.width; x += step) t.start.push_back(float(x) + 0.5f), t.start.push_back(float(y) + 0.5f);
  const size_t P = t.start.size() / 2;
  t.positions.resize(size_t(s.frames));
  const int window = std::max(1, r.window);
  for (int f0 = 0; f0 < s.frames; f0 += window) {
    const int n = std::min(window, s.frames - f0);
    // Brightness (mean over channels) of the window's first frame, against its maximum.
    float peak = 0;
    std::vector<float> grey(s.plane(), 0.f);
    for (int c = 0; c < s.channels; ++c)
      for (size_t i = 0; i < s.plane(); ++i) grey[i] += r.rec.plane(f0, c)[i] / float(s.channels);
    for (float g : grey) peak = std::max(peak, g);
    for (size_t p = 0; p < P; ++p) {
      const size_t i = size_t(t.start[2 * p + 1]) * size_t(s.width) + size_t(t.start[2 * p]);
      t.on_object.push_back(peak > 0 && grey[i] > kOnObject * peak);
    }
    const auto tracks = track_points(r.motion.frames(f0, n), 0, t.start);
    for (int f = 0; f < n; ++f) t.positions[size_t(f0 + f)] = tracks[size_t(f)];
  }
  return t;
}

void write_trajectories(const std::string& dir, const InrResult& r) {
  const Shape& s = r.rec.shape;
  const int F = s.frames, window = std::max(1, r.window);
  const Trajectories t = trajectories(r);
  const size_t P = t.start.size() / 2;
  std::string csv = "point,window,frame,x,y,dx,dy,on_object\n";
  for (int w0 = 0; w0 < F; w0 += window)
    for (size_t p = 0; p < P; ++p)
      for (int f = w0; f < std::min(F, w0 + window); ++f) {
        const float x = t.positions[size_t(f)][2 * p], y = t.positions[size_t(f)][2 * p + 1];
        char line[200];
        std::snprintf(line, sizeof line, "%zu,%d,%d,%.4f,%.4f,%.4f,%.4f,%d\n", p, w0 / window, f, x, y, x - t.start[2 * p],
                      y - t.start[2 * p + 1], int(t.on_object[size_t(w0 / window) * P + p]));
        csv += line;
      }
  write_text(dir + "/trajectories.csv", csv);
  // The picture, upscaled so the paths are visible: first frame grey, last frame magenta.
  const int up = std::max(1, 512 / std::max(s.height, s.width));
  const int H = s.height * up, W = s.width * up;
  Video img(Shape{1, 3, H, W});
  float m0 = 0, m1 = 0;
  for (int c = 0; c < s.channels; ++c)
    for (size_t i = 0; i < s.plane(); ++i) {
      m0 = std::max(m0, r.rec.plane(0, c)[i]);
      m1 = std::max(m1, r.rec.plane(F - 1, c)[i]);
    }
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      float g0 = 0, g1 = 0;
      for (int c = 0; c < s.channels; ++c) {
        g0 += r.rec.at(0, c, y / up, x / up) / float(s.channels);
        g1 += r.rec.at(F - 1, c, y / up, x / up) / float(s.channels);
      }
      g0 = m0 > 0 ? g0 / m0 : 0, g1 = m1 > 0 ? g1 / m1 : 0;
      img.at(0, 0, y, x) = std::min(1.f, 0.5f * g0 + 0.6f * g1);
      img.at(0, 1, y, x) = 0.5f * g0;
      img.at(0, 2, y, x) = std::min(1.f, 0.5f * g0 + 0.6f * g1);
    }
  // Paths: a line from frame to frame and a dot per frame, blue (first) through green to
  // yellow (last).
  auto put = [&](int x, int y, const float* col) {
    if (x < 0 || y < 0 || x >= W || y >= H) return;
    for (int c = 0; c < 3; ++c) img.at(0, c, y, x) = col[c];
  };
  for (int f = 0; f < F; ++f) {
    const float tt = F > 1 ? float(f) / float(F - 1) : 0.f;
    const float col[3] = {tt, 0.3f + 0.6f * tt, 1.f - tt};
    const int w = f / window;
    for (size_t p = 0; p < P; ++p) {
      if (!t.on_object[size_t(w) * P + p]) continue;
      const float x1 = t.positions[size_t(f)][2 * p] * float(up), y1 = t.positions[size_t(f)][2 * p + 1] * float(up);
      if (f > w * window) {
        const float x0 = t.positions[size_t(f - 1)][2 * p] * float(up), y0 = t.positions[size_t(f - 1)][2 * p + 1] * float(up);
        const int steps = std::max(1, int(std::ceil(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0)))));
        for (int k = 0; k <= steps; ++k) {
          const float a = float(k) / float(steps);
          put(int(x0 + a * (x1 - x0)), int(y0 + a * (y1 - y0)), col);
        }
      }
      put(int(x1), int(y1), col);
    }
  }
  write_png(dir + "/trajectories.png", img, 0, 8, 1.f);
}

}  // namespace stinr::cli
