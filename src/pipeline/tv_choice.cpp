#include "pipeline/tv_choice.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/rng.hpp"
#include "pipeline/baselines.hpp"
#include "recon/diffuser_model.hpp"

namespace stinr::pipeline {

void refine_tv_choice(TvChoice& c) {
  c.tv = c.best_candidate;
  const size_t n = c.candidates.size();
  const size_t k = size_t(std::find(c.candidates.begin(), c.candidates.end(), c.best_candidate) - c.candidates.begin());
  if (n != c.held_out.size() || k == 0 || k + 1 >= n) return;  // an end of the range (or none): as it is
  const double em = c.held_out[k - 1], e0 = c.held_out[k], ep = c.held_out[k + 1], den = em - 2 * e0 + ep;
  if (!(den > 0) || !std::isfinite(den)) return;
  // The candidates are kTvChoiceStep decades apart; e0 <= em, ep puts the vertex within half a
  // step of candidate k.
  const double d = std::clamp(0.5 * (em - ep) / den, -0.5, 0.5);
  c.tv = float(c.candidates[k] * std::pow(10.0, kTvChoiceStep * d));
}

TvChoice choose_tv(Backend& be, const Video& psf, const Video& meas, const std::string& method, float centre, int iters,
                   const Video& weights, uint64_t seed, const Observer& obs) {
  if (method != "fista" && method != "fista-avg") bad_input("choose_tv: method '" + method + "' is not fista or fista-avg");
  BaselineSpec base;
  base.method = method, base.iters = iters, base.window = 0, base.weights = weights;
  return choose_tv(be, psf, meas, base, centre, seed, obs);
}

HeldOutTest::HeldOutTest(Backend& be, const Video& psf, const Video& meas, const Video& weights, uint64_t seed)
    : be_(be), psf_(psf), meas_(meas), weights_(weights), A_(std::make_unique<DiffuserModel>(be, psf, meas.shape.frames)) {
  if (!weights.data.empty() && !(weights.shape == meas.shape))
    bad_input("choose_tv: the weights' shape " + weights.shape.str() + " is not the measurements' " + meas.shape.str());
  const Shape& s = meas.shape;
  // The held-out pixels: one draw per channel and pixel, shared by every frame.
  held_.resize(size_t(s.channels) * s.plane());
  Rng rng(seed * 0x2545F4914F6CDD1Dull + 99);
  for (size_t i = 0; i < held_.size(); ++i) held_[i] = rng.uniform() < kTvHoldout;
  kept_ = Video(s, 1.f);
  for (int f = 0; f < s.frames; ++f)
    for (size_t i = 0; i < held_.size(); ++i) {
      float& v = kept_.plane(f, 0)[i];
      v = held_[i] ? 0.f : (weights.data.empty() ? 1.f : weights.plane(f, 0)[i]);
    }
  xb_ = be.alloc(meas.data.size()), ab_ = be.alloc(meas.data.size());
}

HeldOutTest::~HeldOutTest() = default;

double HeldOutTest::error(BaselineSpec spec, const Observer& obs) {
  spec.weights = kept_, spec.history = false, spec.truth = Video();
  BaselineResult r;
  try {
    r = run_baseline(be_, psf_, meas_, spec, obs);
  } catch (const BaselineInterrupted&) {
    throw Error(ErrorKind::Interrupted, "interrupted while choosing the TV weight (candidate " + num(spec.tv, 3) +
                                            "), before the reconstruction: nothing to keep; rerun it");
  }
  be_.upload(*xb_, r.rec.data.data());
  A_->apply(*xb_, *ab_);
  std::vector<float> ax(meas_.data.size());
  be_.download(*ab_, ax.data());
  const Shape& s = meas_.shape;
  double err = 0;
  long n = 0;
  for (int f = 0; f < s.frames; ++f)
    for (size_t i = 0; i < held_.size(); ++i) {
      const size_t e = size_t(f) * held_.size() + i;
      if (!held_[i] || (!weights_.data.empty() && weights_.data[e] == 0.f)) continue;  // saturated values say nothing
      err += double(ax[e] - meas_.data[e]) * (ax[e] - meas_.data[e]), ++n;
    }
  return n > 0 ? err / double(n) : 0;
}

TvChoice choose_tv(Backend& be, const Video& psf, const Video& meas, const BaselineSpec& base, float centre, uint64_t seed,
                   const Observer& obs) {
  const std::string& method = base.method;
  const int iters = base.iters;
  if (method != "fista" && method != "fista-avg" && method != "fista-st")
    bad_input("choose_tv: method '" + method + "' is not fista, fista-avg or fista-st");
  if (!(centre > 0) || !std::isfinite(centre)) bad_input("choose_tv: the centre weight must be finite and > 0");
  if (iters < 1) bad_input("choose_tv: iters must be at least 1, not " + std::to_string(iters));
  HeldOutTest test(be, psf, meas, base.weights, seed);
  TvChoice c;
  double best = 0;
  for (int k = -kTvChoiceSteps; k <= kTvChoiceSteps; ++k) {
    BaselineSpec spec = base;
    spec.tv = float(centre * std::pow(10.0, kTvChoiceStep * k));
    const double err = test.error(spec, obs);
    c.candidates.push_back(spec.tv);
    c.held_out.push_back(err);
    if (c.candidates.size() == 1 || err < best) best = err, c.best_candidate = spec.tv;
  }
  refine_tv_choice(c);
  std::string list;
  for (size_t i = 0; i < c.candidates.size(); ++i) list += (i ? ", " : "") + num(c.candidates[i], 3) + " (" + num(c.held_out[i], 4) + ")";
  obs.note("tv by validation (" + method + ", " + std::to_string(iters) + " iterations, " + num(100 * kTvHoldout, 3) +
           "% of the pixels held out): " + num(c.tv, 3) +
           (c.tv != c.best_candidate ? " (between the candidates: the held-out errors' parabola)" : "") + " of " + list);
  return c;
}

}  // namespace stinr::pipeline
