// The INR's motion priors, apart from the model they weigh: the L2 prior on the displacement,
// the motion-TV prior between a step's frames (motion_tv_grad) and the motion gate, a
// static/dynamic split (InrConfig::motion_gate), composed of existing kernels.
#include <algorithm>
#include <cmath>

#include "inr/inr.hpp"

namespace stinr {

HashEncodeParams gate_grid_params(const Shape& s, uint32_t n) {
  // One dense level of cells about kGateCellPx pixels on the longer side, two features (x, y).
  const uint32_t cells = std::max(2u, uint32_t(std::lround(double(std::max(s.height, s.width)) / kGateCellPx)));
  HashEncodeParams p{n, 2, 1, 2, 0, cells, 1.f};
  while ((1ull << p.log2_size) < uint64_t(cells + 1) * (cells + 1)) ++p.log2_size;
  return p;
}

void Inr::add_motion_prior(uint32_t n, size_t b0, uint32_t nb, size_t frames) {
  const View top = motion_.top_delta(n);
  if (gated()) {  // dL/dx' to dL/d(dx, dy), then the prior on the raw (dx, dy): 2 lambda d / n
    gate_backward(nb);
    if (cfg_.motion_l2 > 0) be_.axpby({2 * n, 2.f * cfg_.motion_l2 / float(step_points_), 1.f}, View(*dm_, 0, size_t(n) * 2), top);
    return;  // (no motion-TV prior with the gate)
  }
  if (cfg_.motion_l2 > 0) {
    // d = x' - x: the gradient of lambda mean |d|^2 over the step's points, 2 lambda d / n,
    // added as two fixed-order updates (x' then -x).
    const float c = 2.f * cfg_.motion_l2 / float(step_points_);
    be_.axpby({2 * n, c, 1.f}, motion_.output(n), top);
    be_.axpby({2 * n, -c, 1.f}, View(*grid_, 0, size_t(n) * 2), top);
  }
  if (!(cfg_.motion_tv > 0) || frames < 2) return;
  if (nb == frames)  // the whole step at once: from its x' (the same bits as through gxp_)
    be_.motion_tv_grad(motion_tv_params(nb), motion_.output(n), top);
  else  // top + 1 g: the same sum as motion_tv_grad's g + weight d, since g = 0 + weight d there
    be_.axpby({2 * n, 1.f, 1.f}, View(*gxp_, b0 * N_ * 2, size_t(n) * 2), top);
}

View Inr::gate_table() const { return View(*store_.params, gate_offset_, n_params_ - gate_offset_); }

void Inr::gate_values(const View& xy, uint32_t n) {
  const uint32_t m = 2 * n;
  be_.hash_encode(gate_grid_params(shape_, n), xy.sub(0, m), gate_table(), View(*ga_, 0, m));  // the logits at the points
  be_.inr_output({m, 1, 1.f, 0}, View(*ga_, 0, m), View(*gv_, 0, m));  // g = s(a), point-major like (dx, dy)
}

void Inr::gate_forward(uint32_t nb) {
  const uint32_t m = 2 * N_;
  gate_values(View(*grid_, 0, size_t(m)), N_);
  const View d = motion_.output(nb * N_);
  be_.axpby({nb * m, 1.f, 0.f}, d, View(*dm_, 0, size_t(nb) * m));  // the raw output, for the backward pass
  for (uint32_t b = 0; b < nb; ++b) be_.vmul({m}, *gv_, d.sub(size_t(b) * m, m));
}

void Inr::gate_backward(uint32_t nb) {
  const uint32_t m = 2 * N_;
  const View top = motion_.top_delta(nb * N_);
  for (uint32_t b = 0; b < nb; ++b) {  // dL/dg += d * dL/dx', frame by frame in order; dL/dd = g * dL/dx'
    be_.axpby({m, 1.f, 0.f}, View(*dm_, size_t(b) * m, m), *gs_);
    be_.vmul({m}, top.sub(size_t(b) * m, m), *gs_);
    be_.axpby({m, 1.f, 1.f}, *gs_, *gacc_);
    be_.vmul({m}, *gv_, top.sub(size_t(b) * m, m));
  }
}

float Inr::gate_weight() const {
  const double d = cfg_.gate_delay, at = cfg_.iterations > 0 ? double(k_) / cfg_.iterations : 1.0;
  return d > 0 ? float(cfg_.motion_gate * std::clamp((at - d) / d, 0.0, 1.0)) : cfg_.motion_gate;
}

void Inr::gate_finalize() {
  const uint32_t m = 2 * N_;
  be_.axpby({m, gate_weight() / float(m), 1.f}, View(*ones_, 0, m), *gacc_);  // + d(mean g)/dg
  be_.inr_output_backward({m, 1, 1.f, 0}, *ga_, *gacc_, *gs_);                   // dL/da at the pixels
  const HashEncodeParams gp = gate_grid_params(shape_, N_);
  be_.hash_encode_backward(gp, View(*grid_, 0, m), *gs_, *gate_acc_);
  be_.hash_grad_finalize({uint32_t(n_params_ - gate_offset_), 0}, *gate_acc_, View(*store_.grads, gate_offset_, n_params_ - gate_offset_));
}

MotionTvGradParams Inr::motion_tv_params(uint32_t frames) const {
  const float eps = cfg_.motion_tv_eps;
  return {N_, frames, cfg_.motion_tv / float(step_points_), eps * eps};
}

void Inr::motion_tv_buffers(size_t frames) {
  const size_t m = frames * N_ * 2;
  if (xpb_ && xpb_->size() >= m) return;
  if (xpb_) be_.sync();  // a larger step than the last (gradient() of a longer list): the old ones may be in use
  xpb_ = be_.alloc(m);
  gxp_ = be_.alloc(m);
  const std::vector<float> zeros(m, 0.f);
  be_.upload(*xpb_, zeros.data());
  be_.upload(*gxp_, zeros.data());
}

void Inr::motion_tv_batch(const std::vector<int>& batch) {
  motion_tv_buffers(batch.size());
  const View grid(*grid_, 0, size_t(N_) * 2), xp = motion_.output(N_);
  for (size_t b = 0; b < batch.size(); ++b) {  // x' = x + d, as render_batch computes it
    build_motion_input({batch[b]}, N_, grid, *motion_in_);
    motion_.forward(N_, *motion_in_);
    be_.axpby({2 * N_, 1.f, 1.f}, grid, xp);
    be_.axpby({2 * N_, 1.f, 0.f}, xp, View(*xpb_, b * N_ * 2, size_t(N_) * 2));
  }
  const size_t m = batch.size() * N_ * 2;
  be_.axpby({uint32_t(m), 0.f, 0.f}, View(*xpb_, 0, m), View(*gxp_, 0, m));  // zeros (x' is finite)
  be_.motion_tv_grad(motion_tv_params(uint32_t(batch.size())), View(*xpb_, 0, m), View(*gxp_, 0, m));
}

}  // namespace stinr
