// The INR's step: the batch's frames rendered (motion, warp, encoding, object), the forward
// model's residual, the backward pass through every part, and Adam over the parameter groups.
#include "inr/inr.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr {

void Inr::build_motion_input(const std::vector<int>& frames, uint32_t per_frame, const View& coords, const View& motion_in) {
  const uint32_t W = motion_in_width_, n = uint32_t(frames.size()) * per_frame;
  for (size_t b = 0; b < frames.size(); ++b)  // t per point
    be_.axpby({per_frame, frame_time(frames[b]), 0.f}, View(*ones_, 0, per_frame), View(*tbuf_, b * per_frame, per_frame));
  if (cfg_.motion_grid.on()) {  // (x, y, t) rows, then the grid's features
    be_.encode({n, 2, 0, 3}, coords, View(*xyt_, 0, size_t(n - 1) * 3 + 2));
    be_.encode({n, 1, 0, 3}, View(*tbuf_, 0, n), View(*xyt_, 2, size_t(n - 1) * 3 + 1));
    motion_grid_enc_->forward(n, View(*xyt_, 0, size_t(n) * 3), motion_in.sub(0, size_t(n) * W), 1e30f);
    return;
  }
  const uint32_t xy = 2 * (1 + 2 * uint32_t(cfg_.motion_xy_levels));  // gamma(x, y), or x, y at 0 levels
  be_.encode({n, 2, uint32_t(cfg_.motion_xy_levels), W}, coords, motion_in.sub(0, size_t(n - 1) * W + xy));
  be_.encode({n, 1, uint32_t(cfg_.t_levels), W}, View(*tbuf_, 0, n), motion_in.sub(xy, size_t(n - 1) * W + W - xy));
}

void Inr::render_batch(const std::vector<int>& frames) {
  const uint32_t nb = uint32_t(frames.size()), n = nb * N_;
  // Coordinates and time, the Motion MLP, the warp x' = (x, y) + (dx, dy), the encoding, the
  // Object MLP and the output activation; every layer's output stays for the backward pass.
  const View grid(*grid_, 0, size_t(n) * 2);
  if (cfg_.motion) {
    build_motion_input(frames, N_, grid, *motion_in_);
    motion_.forward(n, *motion_in_);
    // The motion output becomes x' in place (the backward pass needs x', not (dx, dy)).
    const View xp = motion_.output(n);
    if (gated()) gate_forward(nb);
    be_.axpby({2 * n, 1.f, 1.f}, grid, xp);
    encode_object(n, xp);
  } else {  // a static scene: x' = x
    encode_object(n, grid);
  }
  object_.forward(n, *object_in_);
  // Point-major rows to planar frames, frame by frame (a frame's channels are its planes).
  const uint32_t C = uint32_t(shape_.channels);
  const View z = object_.output(n);
  for (uint32_t b = 0; b < nb; ++b)
    be_.inr_output({N_, C, cfg_.output_scale, cfg_.output_kind}, z.sub(size_t(b) * N_ * C, size_t(N_) * C),
                   View(*img_, size_t(b) * C * N_, size_t(C) * N_));
}

DiffuserModel& Inr::model(size_t frames) { return frames == 1 ? *A_ : *A_batch_; }

void Inr::encode_object(uint32_t n, const View& xp) { object_enc_->forward(n, xp, *object_in_, alpha()); }

void Inr::step() {
  const int F = shape_.frames, B = std::min(cfg_.frames_per_step, F);
  std::vector<int> batch;
  for (int b = 0; b < B; ++b) {
    if (order_pos_ >= order_.size()) {  // a new epoch: a fresh seeded shuffle
      order_.resize(size_t(F));
      for (int f = 0; f < F; ++f) order_[size_t(f)] = f;
      Rng rng(shuffle_state_++);
      for (int i = F - 1; i > 0; --i) std::swap(order_[size_t(i)], order_[size_t(rng.next() % uint64_t(i + 1))]);
      order_pos_ = 0;
    }
    batch.push_back(order_[order_pos_++]);
  }
  gradient(batch);
  // Adam, one group per part (the Motion MLP, the Object MLP, the grids' tables, the gate's
  // logits), learning rates decaying exponentially to lr * lr_decay.
  ++k_;
  const double decay = exponential_decay(double(cfg_.lr_decay), k_, cfg_.iterations);
  auto lr = [&](float base) { return float(base * decay * lr_scale_); };
  const size_t nm = n_motion_params_;
  adam_->update(k_, *store_.grads, *store_.params,
                {{0, nm, lr(cfg_.lr_motion)},
                 {nm, grid_offset_ - nm, lr(cfg_.lr_object)},
                 {grid_offset_, gate_offset_ - grid_offset_, lr(cfg_.lr_grid)},
                 {gate_offset_, n_params_ - gate_offset_, lr(cfg_.lr_gate)}});
  if (avg_) avg_->update(k_, *store_.params);
  last_batch_ = batch;
}

void Inr::gradient(const std::vector<int>& batch) {
  const uint32_t C = uint32_t(shape_.channels), plane = C * N_;
  step_points_ = uint32_t(batch.size()) * N_;
  if (cfg_.motion && cfg_.motion_tv > 0 && batch.size() > B_) motion_tv_batch(batch);
  if (gated()) be_.axpby({2 * N_, 0.f, 0.f}, *gacc_, *gacc_);  // zeros (the sums are finite)
  const float grad_scale = 2.f / (float(batch.size()) * float(C) * float(N_));
  // B_ frames at a time (a step's, when batched), one at a time for what is left, in order.
  for (size_t b0 = 0; b0 < batch.size();) {
    const size_t take = batch.size() - b0 >= B_ ? B_ : 1;
    const std::vector<int> frames(batch.begin() + long(b0), batch.begin() + long(b0 + take));
    const uint32_t nb = uint32_t(take), n = nb * N_;
    render_batch(frames);  // into img_, keeping every activation for the backward pass
    DiffuserModel& A = model(take);
    const View img(*img_, 0, size_t(nb) * plane), resid(*resid_, 0, size_t(nb) * plane), gimg(*gimg_, 0, size_t(nb) * plane);
    A.apply(img, resid);
    for (uint32_t b = 0; b < nb; ++b) {  // r = w (A img - y)
      const size_t f = size_t(frames[b]);
      const View r = resid.sub(size_t(b) * plane, plane);
      be_.axpby({plane, -1.f, 1.f}, View(*meas_, f * plane, plane), r);
      if (weights_) be_.vmul({plane}, View(*weights_, f * plane, plane), r);
    }
    A.adjoint(resid, gimg);
    be_.axpby({nb * plane, grad_scale, 0.f}, gimg, gimg);
    if (cfg_.tv > 0) {  // + (2 / M) mu dTV/dx, every rendered frame's planes
      const float eps = kTvEps * cfg_.output_scale;
      be_.tv_grad({uint32_t(shape_.width), uint32_t(shape_.height), nb * C, grad_scale * cfg_.tv, eps * eps}, img, gimg);
    }
    const View z = object_.output(n), dz = object_.top_delta(n);
    for (uint32_t b = 0; b < nb; ++b)
      be_.inr_output_backward({N_, C, cfg_.output_scale, cfg_.output_kind}, z.sub(size_t(b) * N_ * C, size_t(N_) * C),
                              gimg.sub(size_t(b) * plane, plane), dz.sub(size_t(b) * N_ * C, size_t(N_) * C));
    backward_batch(nb, b0 > 0, b0, batch.size());
    b0 += take;
  }
  // The tables' gradient was summed over the batch in fixed point: to floats once.
  if (grid_acc_) {
    const size_t ng = gate_offset_ - grid_offset_;
    be_.hash_grad_finalize({uint32_t(ng), 0}, *grid_acc_, View(*store_.grads, grid_offset_, ng));
  }
  if (gated()) gate_finalize();
}

void Inr::backward_batch(uint32_t nb, bool accumulate, size_t b0, size_t frames) {
  // The Object MLP from dz down to dL/d(its input), the encoding's backward to dL/dx', which
  // is dL/d(dx, dy), then the Motion MLP (whose input's gradient only a motion grid needs).
  // A grid's table takes its gradient from dL/d(its features) (the MLP's input gradient).
  const uint32_t n = nb * N_;
  const View dinput(*din_, 0, size_t(n) * object_in_width_);
  if (!cfg_.motion) {  // the encoding's input is the fixed grid: no gradient below the Object MLP
    const bool trained = object_enc_->trained();
    object_.backward(nb, *object_in_, trained ? &dinput : nullptr, accumulate, scratch());
    if (trained) object_enc_->backward(n, View(*grid_, 0, size_t(n) * 2), dinput, nullptr, alpha());
    return;
  }
  object_.backward(nb, *object_in_, &dinput, accumulate, scratch());
  const View xp = motion_.output(n), dxp = motion_.top_delta(n);
  object_enc_->backward(n, xp, dinput, &dxp, alpha());
  add_motion_prior(n, b0, nb, frames);
  if (!cfg_.motion_grid.on()) {
    motion_.backward(nb, *motion_in_, nullptr, accumulate, scratch());
    return;
  }
  const View dmotion(*din_, 0, size_t(n) * motion_in_width_);
  motion_.backward(nb, *motion_in_, &dmotion, accumulate, scratch());
  motion_grid_enc_->backward(n, View(*xyt_, 0, size_t(n) * 3), dmotion, nullptr, 1e30f);
}


}  // namespace stinr
