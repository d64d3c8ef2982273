// The INR's losses (the batch's, validation's held-out one, with the priors) and what it
// renders (frames and displacements, with the averaged parameters when there are some).
#include "inr/inr.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr {

double Inr::loss() { return last_batch_.empty() ? -1 : batch_loss(last_batch_); }

double Inr::relative(double loss) const {
  double e = 0, mean = 0;
  for (int f : last_batch_) e += frame_energy_[size_t(f)];
  for (double v : frame_energy_) mean += v / double(frame_energy_.size());
  // Values per frame over the batch's energy; a dark batch counts as a hundredth of a mean one.
  const double values = double(last_batch_.size()) * shape_.channels * N_;
  return loss * values / std::max(e, 0.01 * mean * double(last_batch_.size()) + 1e-30);
}

double Inr::batch_loss(const std::vector<int>& batch) {
  double tv = 0, motion = 0, motion_tv = 0;
  const double e = residual_energy(batch, weights_.get(), &tv, &motion, &motion_tv);
  const double values = double(batch.size()) * shape_.channels * N_, points = double(batch.size()) * N_;
  double gate = 0;
  if (gated()) {  // the gate's values of the last render (the same parameters)
    std::vector<float> g(size_t(N_) * 2);
    be_.download(*gv_, g.data());
    for (float v : g) gate += double(v) / double(g.size());
  }
  return (e + 2.0 * cfg_.tv * tv) / values + (cfg_.motion_l2 * motion + cfg_.motion_tv * motion_tv) / points +
         double(gate_weight()) * gate;
}

// Sum over `frames` of the squared residual A render - y, times `mask` where given; with tv and
// motion given, also the priors' sums over the same frames (in double, from the rendered
// frames and the warped points: what the gradient's tv_grad and motion prior differentiate).
double Inr::residual_energy(const std::vector<int>& frames, Buffer* mask, double* tv, double* motion, double* motion_tv) {
  const int C = shape_.channels;
  const uint32_t n = uint32_t(C) * N_;
  const bool priors = tv && motion && motion_tv && (cfg_.tv > 0 || cfg_.motion_l2 > 0 || cfg_.motion_tv > 0);
  double s = 0;
  std::vector<float> r(n), x(priors ? n : 0), xp(priors && cfg_.motion ? 2 * N_ : 0), grid(xp.size()), last_xp;
  if (!grid.empty()) be_.download(View(*grid_, 0, grid.size()), grid.data());
  const View img(*img_, 0, n), resid(*resid_, 0, n);
  const double eps = double(kTvEps) * cfg_.output_scale, W = shape_.width, H = shape_.height;
  for (int f : frames) {
    render_frame(f);
    if (priors) {
      be_.download(img, x.data());
      for (size_t o = 0; o < n; o += N_)
        for (size_t i = 0; i < size_t(H); ++i)
          for (size_t j = 0; j < size_t(W); ++j) {
            const double c = x[o + i * size_t(W) + j];
            const double dx = j + 1 < size_t(W) ? x[o + i * size_t(W) + j + 1] - c : 0;
            const double dy = i + 1 < size_t(H) ? x[o + (i + 1) * size_t(W) + j] - c : 0;
            *tv += std::sqrt(dx * dx + dy * dy + double(float(eps) * float(eps)));
          }
      if (!xp.empty()) {
        if (gated()) {  // the prior weighs the raw (dx, dy)
          be_.download(View(*dm_, 0, xp.size()), xp.data());
          for (float v : xp) *motion += double(v) * v;
        } else {
          be_.download(motion_.output(N_), xp.data());
          for (size_t i = 0; i < xp.size(); ++i) *motion += (double(xp[i]) - grid[i]) * (double(xp[i]) - grid[i]);
        }
        if (!last_xp.empty()) {  // the pair (previous frame, this one) of the motion-TV prior
          const double e2 = double(cfg_.motion_tv_eps) * cfg_.motion_tv_eps;
          for (size_t i = 0; i < xp.size(); i += 2) {
            const double ax = double(xp[i]) - last_xp[i], ay = double(xp[i + 1]) - last_xp[i + 1];
            *motion_tv += std::sqrt(ax * ax + ay * ay + e2);
          }
        }
        last_xp = xp;
      }
    }
    A_->apply(img, resid);
    be_.axpby({n, -1.f, 1.f}, View(*meas_, size_t(f) * n, n), resid);
    if (mask) be_.vmul({n}, View(*mask, size_t(f) * n, n), resid);
    be_.download(resid, r.data());
    for (float v : r) s += double(v) * v;
  }
  return s;
}

void Inr::set_holdout(const Video& mask) {
  if (!(mask.shape == shape_)) bad_input("INR: the held-out mask is " + mask.shape.str() + " but the measurements are " + shape_.str());
  holdout_ = be_.alloc(mask.data.size());
  be_.upload(*holdout_, mask.data.data());
  holdout_count_ = 0;
  for (float v : mask.data) holdout_count_ += v;
}

std::vector<float> Inr::rendered_values() const { return get(avg_ ? *avg_->values() : *store_.params); }

template <class F>
auto Inr::with_averaged(F&& f) {
  if (!avg_) return f();
  std::swap(store_.params, avg_->values());
  struct Back {
    Inr* self;
    ~Back() { std::swap(self->store_.params, self->avg_->values()); }
  } back{this};
  return f();
}

double Inr::holdout_loss() {
  if (!holdout_ || holdout_count_ <= 0) return -1;
  std::vector<int> all(size_t(shape_.frames));
  for (int f = 0; f < shape_.frames; ++f) all[size_t(f)] = f;
  return with_averaged([&] { return residual_energy(all, holdout_.get()) / holdout_count_; });
}

Video Inr::render() {
  return with_averaged([&] {
    Video out(shape_);
    for (int f = 0; f < shape_.frames; ++f) {
      render_frame(f);
      be_.download(View(*img_, 0, size_t(shape_.channels) * N_), out.plane(f, 0));
    }
    return out;
  });
}

std::vector<float> Inr::displacement(const std::vector<float>& xy, int frame) {
  const uint32_t n = uint32_t(xy.size() / 2);
  if (n == 0 || n > N_) bad_input("INR: displacement wants 1 to " + std::to_string(N_) + " points");
  if (!cfg_.motion) return std::vector<float>(xy.size(), 0.f);  // a static scene does not move
  auto pts = be_.alloc(xy.size());
  be_.upload(*pts, xy.data());
  return with_averaged([&] {
    build_motion_input({frame}, n, *pts, *motion_in_);
    motion_.forward(n, *motion_in_);
    const View d = motion_.output(n);
    if (gated()) {  // times the gate at the same points
      gate_values(*pts, n);
      be_.vmul({2 * n}, View(*gv_, 0, size_t(n) * 2), d);
    }
    std::vector<float> v(xy.size());
    be_.download(d, v.data());
    return v;
  });
}

}  // namespace stinr
