#include "pipeline/baselines.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/settings.hpp"
#include "inr/inr.hpp"
#include "recon/admm.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/weighted_operator.hpp"
#include "recon/drive.hpp"
#include "recon/fista.hpp"
#include "recon/wiener.hpp"
#include "pipeline/checkpoint_clock.hpp"
#include "pipeline/drive_progress.hpp"
#include "plan/plan.hpp"
#include "pipeline/windows.hpp"

namespace stinr::pipeline {
namespace {

// ADMM's and Wiener's PSF: one factor s for all channels, so the colour balance of a
// sum-1-per-channel PSF is kept, and the mean over channels of ||h_c||^2 becomes 1. Their
// estimate x' of A_s x' = y is then x / s in the unit of A x = y (the PSF at sum 1).
struct UnitPsf {
  Video psf;
  double s = 1;
};

UnitPsf unit_energy(const Video& psf) {
  double e = 0;
  for (float v : psf.data) e += double(v) * v;
  UnitPsf u{psf, 1 / std::sqrt(e / psf.shape.channels)};
  for (auto& v : u.psf.data) v = float(v * u.s);
  return u;
}

}  // namespace

double zero_residual(const Video& meas) {
  double z = 0;
  for (float v : meas.data) z += 0.5 * double(v) * v;
  return z;
}

bool is_baseline(const std::string& m) {
  return m == "fista" || m == "fista-avg" || m == "fista-st" || m == "admm" || m == "wiener";
}

float output_scale_estimate(Backend& be, const Video& psf, const Video& meas) {
  BaselineSpec s;
  s.method = "fista";  // frame by frame: the mean of the frames would dim a moving object
  s.iters = 50;
  s.tv = 1e-3f;
  return output_scale_from(run_baseline(be, psf, meas, s).rec);
}

BaselineSpec baseline_spec(const std::string& method, const FistaOptions& o) {
  if (method != "fista" && method != "fista-avg" && method != "fista-st")
    bad_setting("method", "'" + method + "'", "expected fista, fista-avg or fista-st");
  BaselineSpec s;
  s.method = method;
  s.iters = o.iters.value_or(kDefaultIters);
  s.tv = o.tv.value_or(kDefaultTvFista);
  s.window = o.window.value_or(0);
  s.fista_step_scale = o.step_scale.value_or(1.f);
  if (o.tv_time) s.tv_time = *o.tv_time;
  const std::string norm = o.tv_time_norm.value_or("joint");
  if (norm != "joint" && norm != "split") bad_setting("tv_time_norm", "'" + norm + "'", "expected joint or split");
  s.tv_time_joint = norm == "joint";
  s.overlap = o.overlap;
  if (method != "fista-st")  // space-time settings given to a frame-by-frame method
    for (const auto& [name, given] : {std::pair{"tv_time", bool(o.tv_time)}, {"tv_time_norm", bool(o.tv_time_norm)},
                                      {"overlap", bool(o.overlap)}, {"tv_choice", bool(o.tv_choice)}})
      if (given) bad_setting(name, "(given)", "applies to fista-st only, not to " + method);
  if (o.tv_choice && *o.tv_choice != "heldout" && *o.tv_choice != "rule")
    bad_setting("tv_choice", "'" + *o.tv_choice + "'", "expected heldout or rule");
  if (s.overlap && s.window > 0 && *s.overlap > s.window / 2)
    bad_setting("overlap", std::to_string(*s.overlap), "at most half a window (" + std::to_string(s.window / 2) + " of " +
                                                           std::to_string(s.window) + ")");
  return s;
}

BaselineSpec baseline_spec(const AdmmOptions& o) {
  BaselineSpec s;
  s.method = "admm";
  s.iters = o.iters.value_or(kDefaultIters);
  s.tv = o.tv.value_or(kDefaultTvAdmm);
  s.mu1 = o.mu1.value_or(s.mu1), s.mu2 = o.mu2.value_or(s.mu2), s.mu3 = o.mu3.value_or(s.mu3);
  s.window = o.window.value_or(0);
  return s;
}

BaselineSpec baseline_spec(const WienerOptions& o) {
  BaselineSpec s;
  s.method = "wiener";
  s.iters = 1;
  s.lambda = o.lambda.value_or(kDefaultWienerLambda);
  s.window = o.window.value_or(0);
  return s;
}

namespace {

using Clock = std::chrono::steady_clock;

// One image for the window: averaged FISTA, and space-time TV at its time-constant limit.
bool one_image(const BaselineSpec& spec) {
  return spec.method == "fista-avg" || (spec.method == "fista-st" && spec.time_constant());
}
// The space-time term of a fista-st window (none at the limit: one image has no time).
std::optional<TimeTerm> time_term(const BaselineSpec& spec) {
  if (spec.method != "fista-st" || spec.time_constant()) return std::nullopt;
  return TimeTerm{spec.tv_time, spec.tv_time_joint};
}

// A window's measurements and weights as its solver takes them: averaged FISTA's mean of the
// frames (and the product of their weights), W y for the weighted FISTA, ADMM's unit norm.
struct BatchData {
  Video y, w;
  double y_scale = 1;  // y as given = y_scale x this y (ADMM's unit norm)
};

BatchData batch_data(const Video& meas, const BaselineSpec& spec, int f0, int n) {
  const Shape& s = meas.shape;
  const bool avg = one_image(spec);
  BatchData b{meas.frames(f0, n), spec.weights.data.empty() ? Video() : spec.weights.frames(f0, n)};
  Video &y = b.y, &w = b.w;
  if (avg) {  // the mean of the window's measurements, reconstructed once
    Video mean(Shape{1, s.channels, s.height, s.width});
    for (int f = 0; f < n; ++f)
      for (size_t i = 0; i < mean.data.size(); ++i) mean.data[i] += y.plane(f, 0)[i] / float(n);
    y = std::move(mean);
    if (!w.data.empty()) {
      Video all(Shape{1, s.channels, s.height, s.width}, 1.f);
      for (int f = 0; f < n; ++f)
        for (size_t i = 0; i < all.data.size(); ++i) all.data[i] *= w.plane(f, 0)[i];
      w = std::move(all);
    }
  }
  if (!w.data.empty() && (spec.method == "fista" || spec.method == "fista-st" || avg))
    for (size_t i = 0; i < y.data.size(); ++i) y.data[i] *= w.data[i];  // W y: the kept values
  if (spec.method == "admm") {  // the tutorial's units: each frame of unit L2 norm on average
    double e = 0;
    for (float v : y.data) e += double(v) * v;
    if (e > 0) {
      b.y_scale = std::sqrt(e / n);
      for (auto& v : y.data) v = float(v / b.y_scale);
    }
  }
  return b;
}

// fista-st's checkpoints (BaselineHooks): when one is due at a checked iteration, the finished
// windows' frames and the window being fitted's FISTA state go to the hook.
class Checkpoints {
 public:
  Checkpoints(const BaselineHooks& hooks, const BaselineResult& res, int iters, Clock::time_point t0)
      : hooks_(hooks), res_(res), iters_(iters), t0_(t0) {
    if (hooks.resume) rec_ = hooks.resume->rec;
  }
  bool on() const { return bool(hooks_.checkpoint); }
  // After iteration `it` of window k, checked by the guard (its best loss and the window's
  // rollbacks), when one is due or `now` (an interrupt).
  // done_rollbacks: the finished windows'.
  void at(int k, int it, const FistaState& s, double best, int done_rollbacks, int window_rollbacks, bool now = false) {
    if (!on() || !(now || clock_.due(k * iters_ + it, hooks_.checkpoint_every, hooks_.checkpoint_seconds))) return;
    BaselineCheckpoint c;
    c.tv = res_.tv, c.window = k, c.rollbacks = done_rollbacks + window_rollbacks, c.window_rollbacks = window_rollbacks;
    c.best_loss = best, c.residual = res_.residual, c.zero_residual = res_.zero_residual;
    c.rec = rec_, c.state = s, c.history = res_.history;
    c.seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    hooks_.checkpoint(std::move(c));
    clock_.reset(k * iters_ + it);
  }
  // Window k's frames, finished.
  void finished(const Video& frames) { rec_.insert(rec_.end(), frames.data.begin(), frames.data.end()); }

 private:
  const BaselineHooks hooks_;  // a copy: the caller may pass a temporary
  const BaselineResult& res_;
  const int iters_;
  const Clock::time_point t0_;
  CheckpointClock clock_;
  std::vector<float> rec_;
};

// One window's solve by the spec's method: its estimate into x, its sums and history into res.
class BaselineBatch {
 public:
  BaselineBatch(Backend& be, const BaselineSpec& spec, const Observer& obs, const DivergenceGuard& guard, int f0, int n,
                const BatchData& d, BaselineResult& res, Clock::time_point t0)
      : be_(be), spec_(spec), obs_(obs), guard_(guard), f0_(f0), n_(n), y_(d.y), w_(d.w), res_(res), t0_(t0),
        label_(spec.method + " frames " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1)), yb_(be.alloc(d.y.data.size())) {
    be.upload(*yb_, y_.data.data());
  }

  // The iteration an interrupt stopped the batch at, or -1 when it finished. With `cp` (fista-st
  // with checkpoints) checkpoints are taken as window k; `from` continues a checkpoint's state.
  int fista(const Video& psf, std::vector<float>& x, Checkpoints* cp = nullptr, int k = 0, const BaselineCheckpoint* from = nullptr) {
    DiffuserModel model(be_, psf, y_.shape.frames);
    std::unique_ptr<WeightedOperator> weighted;
    if (!w_.data.empty()) weighted = std::make_unique<WeightedOperator>(model, w_.data);
    LinearOperator& A = weighted ? static_cast<LinearOperator&>(*weighted) : model;
    FistaConfig cfg;
    cfg.weight = res_.tv;
    cfg.iterations = spec_.iters;
    cfg.step_scale = spec_.fista_step_scale;
    cfg.time = time_term(spec_);
    cfg.prox_warm_start = cfg.time && spec_.prox_warm_start;
    Fista alg(A, *yb_, cfg);
    double start = zero_residual(y_);
    int before = 0;  // rollbacks of this window before a resume
    if (from) alg.restore(from->state), start = from->best_loss, before = from->window_rollbacks;
    const int done_rollbacks = res_.rollbacks - before;  // the finished windows' (a resume's count holds this one's)
    // The last state the guard passed (the start's until then): what an interrupt saves, so that
    // a resumed run replays the steps after it and checks where an uninterrupted one does.
    struct Good {
      FistaState state;
      double best = 0;
      int rollbacks = 0;
    } good;
    std::function<void(const Driver<Fista>&)> after;
    if (cp && cp->on()) {
      good = Good{alg.state(), start, before};
      after = [&](const Driver<Fista>& d) {
        if (d.checked() || d.rolled_back()) good = Good{d.good(), d.best(), d.rollbacks()};
        if (d.checked()) cp->at(k, alg.iteration(), d.good(), d.best(), done_rollbacks, d.rollbacks());
      };
    }
    res_.rollbacks += drive_progress(
        alg, label_, spec_.iters, start, guard_, obs_,
        [&] {
          return "step " + num(alg.step_scale()) + "/L with L = " + num(alg.lipschitz()) + " from power iteration; tv " +
                 num(res_.tv) + (cfg.time ? ", tv_time " + num(cfg.time->weight) : std::string()) +
                 "; the PSF or the measurements may hold extreme values";
        },
        [&](int it, double loss) { record(it, loss, alg.x(), res_.tv, true); }, after, before) - before;
    if (!alg.done() && after) cp->at(k, good.state.k, good.state, good.best, done_rollbacks, good.rollbacks, true);  // interrupted
    res_.residual += alg.data_residual();
    be_.download(alg.x(), x.data());
    return alg.done() ? -1 : alg.iteration();
  }

  int admm(const Video& psf_unit, std::vector<float>& x) {
    AdmmConfig cfg;
    cfg.mu1 = spec_.mu1, cfg.mu2 = spec_.mu2, cfg.mu3 = spec_.mu3, cfg.tau = res_.tv;
    cfg.iterations = spec_.iters;
    Admm alg(be_, psf_unit, *yb_, n_, cfg);
    res_.rollbacks += drive_progress(
        alg, label_, spec_.iters, zero_residual(y_), guard_, obs_,
        [&] {
          return "mu1 " + num(cfg.mu1) + ", mu2 " + num(cfg.mu2) + ", mu3 " + num(cfg.mu3) + ", tv " + num(res_.tv) +
                 "; ADMM has no step size to halve: try the default penalties, or the method fista";
        },
        [&](int it, double loss) { record(it, loss, alg.estimate(), res_.tv, false); });
    res_.residual += alg.data_residual();
    be_.download(alg.estimate(), x.data());
    return alg.done() ? -1 : alg.iteration();
  }

  void wiener(const Video& psf_unit, std::vector<float>& x) {
    Wiener wf(be_, psf_unit, n_, res_.lambda);
    auto xb = be_.alloc(y_.data.size());
    wf.solve(*yb_, *xb);
    be_.download(*xb, x.data());
    // The data term of the forward model for the cropped estimate.
    DiffuserModel A(be_, psf_unit, n_);
    auto axb = be_.alloc(y_.data.size());
    A.apply(*xb, *axb);
    std::vector<float> ax(x.size());
    be_.download(*axb, ax.data());
    double r = 0;
    for (size_t i = 0; i < ax.size(); ++i) r += 0.5 * double(ax[i] - y_.data[i]) * (ax[i] - y_.data[i]);
    res_.residual += r;
    if (spec_.history) {  // one point: the closed form's residual plus lambda/2 ||x||^2
      double x2 = 0;
      for (float v : x) x2 += double(v) * v;
      record(1, r, *xb, 0, true);
      res_.history.back().objective = r + 0.5 * res_.lambda * x2;
    }
  }

 private:
  // A history point: the loss as measured, the objective from the estimate `xv` (y's shape).
  void record(int it, double residual, const View& xv, double regulariser_weight, bool isotropic) {
    if (!spec_.history) return;
    const Shape& s = res_.rec.shape;
    const bool avg = one_image(spec_);
    LossPoint p;
    p.batch = res_.batches, p.iteration = it, p.data_residual = residual;
    p.seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    Video xe(y_.shape);
    be_.download(xv, xe.data.data());
    const std::optional<TimeTerm> time = time_term(spec_);
    p.objective = residual + regulariser_weight * (time ? tv_space_time(xe, time->weight, time->isotropic)
                                                        : isotropic ? tv_isotropic(xe) : tv_anisotropic_circular(xe));
    if (!spec_.truth.data.empty()) {
      Video all(spec_.truth.frames(f0_, n_).shape);
      for (int f = 0; f < n_; ++f)
        std::copy(xe.plane(avg ? 0 : f, 0), xe.plane(avg ? 0 : f, 0) + size_t(s.channels) * s.plane(), all.plane(f, 0));
      score(p, spec_.truth.frames(f0_, n_), all);
    }
    res_.history.push_back(p);
  }

  Backend& be_;
  const BaselineSpec& spec_;
  const Observer& obs_;
  const DivergenceGuard& guard_;
  const int f0_, n_;
  const Video &y_, &w_;
  BaselineResult& res_;
  const Clock::time_point t0_;
  const std::string label_;
  BufferPtr yb_;
};

}  // namespace

namespace {

// 1/2 ||W (A x - y)||^2 of frames x of the measurements' shape (the blended windows of fista-st).
double blended_data_residual(Backend& be, const Video& psf, const Video& meas, const Video& weights, const Video& x) {
  DiffuserModel A(be, psf, meas.shape.frames);
  auto xb = be.alloc(x.data.size()), ab = be.alloc(x.data.size());
  be.upload(*xb, x.data.data());
  A.apply(*xb, *ab);
  std::vector<float> ax(x.data.size());
  be.download(*ab, ax.data());
  double r = 0;
  for (size_t i = 0; i < ax.size(); ++i) {
    const double w = weights.data.empty() ? 1.0 : weights.data[i], d = w * (double(ax[i]) - meas.data[i]);
    r += 0.5 * d * d;
  }
  return r;
}

}  // namespace

BaselineResult run_baseline(Backend& be, const Video& psf, const Video& meas, const BaselineSpec& spec,
                            const Observer& obs, const DivergenceGuard& guard, const BaselineHooks& hooks) {
  if (!is_baseline(spec.method)) bad_input("unknown baseline method '" + spec.method + "'");
  const Shape& s = meas.shape;
  const int F = s.frames;
  const bool avg = one_image(spec), st = spec.method == "fista-st";
  const int window = spec.window > 0 ? std::min(spec.window, F) : F;
  // Windows: batches one after another, or fista-st's windows sharing `overlap` frames.
  const int overlap = st ? spec.overlap.value_or(plan_overlap(F, window, true)) : 0;
  const std::vector<WindowSpan> spans = window_spans(F, window, overlap);
  BaselineResult res;
  res.rec = Video(s);
  res.iterations = spec.method == "wiener" ? 1 : spec.iters;
  res.tv = spec.tv;
  res.lambda = spec.lambda;
  res.overlap = spans.size() > 1 ? overlap : 0;
  if (!spec.truth.data.empty() && !(spec.truth.shape == s))
    bad_setting("truth", spec.truth.shape.str(), "must have the measurements' shape " + s.str());
  const UnitPsf unit = unit_energy(psf);
  const Video& psf_unit = unit.psf;
  const BaselineCheckpoint* from = st ? hooks.resume : nullptr;
  const auto t0 = Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(from ? from->seconds : 0));
  std::vector<WindowOutput> parts;  // fista-st's windows, blended at the end
  size_t first = 0;                 // the window to fit first (a resume's)
  if (from) {  // the finished windows' frames back in place, the sums and the history
    if (from->tv != spec.tv) bad_input("fista-st: the checkpoint's weight " + num(from->tv) + " is not the run's " + num(spec.tv));
    if (from->window < 0 || size_t(from->window) >= spans.size())
      bad_input("fista-st: the checkpoint's window " + std::to_string(from->window) + " is not one of the run's " +
                std::to_string(spans.size()));
    first = size_t(from->window);
    const size_t frame = size_t(s.channels) * s.plane();
    size_t need = 0;
    for (size_t k = 0; k < first; ++k) need += size_t(spans[k].n) * frame;
    if (from->rec.size() != need) bad_input("fista-st: the checkpoint's finished frames do not fit its windows");
    size_t at = 0;
    for (size_t k = 0; k < first; ++k) {
      const WindowSpan& w = spans[k];
      std::copy(from->rec.begin() + long(at), from->rec.begin() + long(at + size_t(w.n) * frame), res.rec.plane(w.f0, 0));
      at += size_t(w.n) * frame;
      if (spans.size() > 1) parts.push_back(WindowOutput{int(k), w.f0, res.rec.frames(w.f0, w.n), {}, std::vector<double>(size_t(w.n), 0.0), 0});
    }
    res.batches = int(first), res.rollbacks = from->rollbacks, res.history = from->history;
    res.residual = from->residual, res.zero_residual = from->zero_residual;
  }
  Checkpoints checkpoints(st ? hooks : BaselineHooks{}, res, spec.iters, t0);
  for (size_t k = first; k < spans.size(); ++k) {
    const int f0 = spans[k].f0, n = spans[k].n;
    const BatchData d = batch_data(meas, spec, f0, n);
    if (spec.method == "admm" && spec.admm_tv_fista_units)  // mu / (||h|| ||y||): unit.s = 1 / ||h||
      res.tv = float(kAdmmRuleFactor * double(*spec.admm_tv_fista_units) * unit.s / d.y_scale);
    std::vector<float> x(d.y.data.size());
    int stopped_at = -1;  // the iteration an interrupt stopped this batch at
    {
      BaselineBatch batch(be, spec, obs, guard, f0, n, d, res, t0);
      const BaselineCheckpoint* cont = from && k == first && !from->state.x.empty() ? from : nullptr;
      if (spec.method == "fista" || st || avg) stopped_at = batch.fista(psf, x, &checkpoints, int(k), cont);
      else if (spec.method == "admm") stopped_at = batch.admm(psf_unit, x);
      else batch.wiener(psf_unit, x);
    }
    res.zero_residual += zero_residual(d.y);
    ++res.batches;
    // ADMM's and Wiener's estimates into the unit of the others: A x = y with the PSF at sum 1.
    if (spec.method == "admm" || spec.method == "wiener") {
      const double to_unit = unit.s * d.y_scale;
      for (float& v : x) v = float(v * to_unit);
    }
    for (int f = 0; f < n; ++f) {
      const float* src = x.data() + (avg ? 0 : size_t(f) * s.channels * s.plane());
      std::copy(src, src + size_t(s.channels) * s.plane(), res.rec.plane(f0 + f, 0));
    }
    if (st && spans.size() > 1)  // (its frames' residuals are not needed: the blend's is computed whole)
      parts.push_back(WindowOutput{int(k), f0, res.rec.frames(f0, n), {}, std::vector<double>(size_t(n), 0.0), 0});
    if (stopped_at < 0) checkpoints.finished(res.rec.frames(f0, n));
    if (obs.stopped()) {
      res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      const bool whole = stopped_at < 0;  // this batch finished before the signal was seen
      throw BaselineInterrupted{std::move(res), whole ? f0 + n : f0, whole ? spec.iters : stopped_at};
    }
  }
  if (!parts.empty() && overlap > 0) {  // the overlaps blended as the INR's windows are
    res.rec = blend_windows(spans, parts, s);
    Video wy = meas;
    if (!spec.weights.data.empty())
      for (size_t i = 0; i < wy.data.size(); ++i) wy.data[i] *= spec.weights.data[i];
    res.zero_residual = zero_residual(wy);
    res.residual = blended_data_residual(be, psf, meas, spec.weights, res.rec);
  }
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace stinr::pipeline
