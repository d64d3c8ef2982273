#include "inr/mlp.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace stinr {

void Mlp::add_layer(uint32_t in, uint32_t out, bool relu, size_t* offset) {
  layers_.push_back({in, out, *offset, relu});
  *offset += size_t(out) * (in + 1);
}

MlpFusedParams Mlp::shape(uint32_t n) const {
  return {n, layers_.front().in, layers_.front().out, uint32_t(layers_.size() - 1), layers_.back().out, half_ ? 1u : 0u};
}

uint32_t Mlp::flags(size_t l) const {
  if (!half_) return 0;
  return kHalfWeights | (l > 0 ? kHalfIn : 0u) | (half_out(l) ? kHalfOut : 0u);
}

void Mlp::plan(uint32_t points, uint32_t frame_points, bool fused, bool half) {
  N_ = frame_points;
  half_ = half;
  fused_ = fused && shape(points).fits();
  if (fused_) {
    try {
      acts_ = be_.alloc(shape(points).acts());
      deltas_ = be_.alloc(shape(points).deltas());
    } catch (const Error& e) {
      // Every layer's outputs in one buffer can exceed a device's buffer range (lavapipe:
      // 128 MiB, which the paper's Object MLP passes at 128 x 128): one buffer per layer then.
      if (e.kind() != ErrorKind::OutOfResources) throw;
      fused_ = false;
      acts_.reset();
      deltas_.reset();
    }
  }
  if (!fused_) {
    for (size_t l = 0; l < layers_.size(); ++l) {
      const size_t count = size_t(points) * layers_[l].out;
      layer_acts_.push_back(be_.alloc(half_out(l) ? half_slots(count) : count));
    }
    top_ = be_.alloc(size_t(points) * layers_.back().out);
  }
}

void Mlp::place_half(size_t* slot) {
  if (fused_) {
    hoffset_ = *slot;
    *slot += shape(1).weight_slots();
    return;
  }
  for (Layer& L : layers_) {
    L.hoffset = *slot;
    *slot += half_slots(size_t(L.out) * (L.in + 1));
  }
}

size_t Mlp::widest() const {
  size_t w = 0;
  for (const Layer& L : layers_) w = std::max<size_t>(w, L.out);
  return w;
}

size_t Mlp::bytes() const {
  size_t floats = (acts_ ? acts_->size() : 0) + (deltas_ ? deltas_->size() : 0) + (top_ ? top_->size() : 0);
  for (const BufferPtr& b : layer_acts_) floats += b->size();
  return floats * sizeof(float);
}

View Mlp::out(size_t l, uint32_t n) const {
  const size_t count = size_t(n) * layers_[l].out, slots = half_out(l) ? half_slots(count) : count;
  return fused_ ? View(*acts_, shape(n).act_offset(uint32_t(l)), slots) : View(*layer_acts_[l], 0, slots);
}

View Mlp::top_delta(uint32_t n) const {
  const size_t count = size_t(n) * layers_.back().out;
  if (fused_) return View(*deltas_, shape(n).delta_offset(uint32_t(layers_.size() - 1)), count);
  return View(*top_, 0, count);
}

View Mlp::weights(size_t l) const {
  const Layer& L = layers_[l];
  const size_t count = size_t(L.out) * (L.in + 1);
  return half_ ? View(*store_.hparams, L.hoffset, half_slots(count)) : View(*store_.params, L.offset, count);
}

View Mlp::fused_weights(const MlpFusedParams& p) const {
  return half_ ? View(*store_.hparams, hoffset_, p.weight_slots()) : View(*store_.params, layers_.front().offset, p.weights());
}

void Mlp::pack_weights() {
  if (!half_) return;
  if (fused_) {
    const size_t count = shape(1).weights();
    be_.pack_half({uint32_t(count)}, View(*store_.params, layers_.front().offset, count),
                  View(*store_.hparams, hoffset_, half_slots(count)));
    return;
  }
  for (const Layer& L : layers_) {
    const size_t count = size_t(L.out) * (L.in + 1);
    be_.pack_half({uint32_t(count)}, View(*store_.params, L.offset, count), View(*store_.hparams, L.hoffset, half_slots(count)));
  }
}

void Mlp::forward(uint32_t n, const View& in) {
  pack_weights();  // the parameters as they are now (after the last step, or averaged)
  if (fused_) {
    const MlpFusedParams p = shape(n);
    const View w = fused_weights(p);
    be_.mlp_fused_forward(p, in, w, View(*acts_, 0, p.acts()));
    return;
  }
  View x = in;
  for (size_t l = 0; l < layers_.size(); ++l) {
    const Layer& L = layers_[l];
    be_.mlp_forward({n, L.in, L.out, L.in, L.out, L.relu ? 1u : 0u, flags(l)}, x, weights(l), out(l, n));
    x = out(l, n);
  }
}

void Mlp::weight_gradients(const Layer& L, const View& delta, const View& a_in, uint32_t nb, bool accumulate, bool half_in) {
  // One sum per frame, in the order of the batch: the same sums as frame by frame. A frame's
  // half rows start at an even element (the widths are even).
  const View g(*store_.grads, L.offset, size_t(L.out) * (L.in + 1));
  const size_t in_count = size_t(N_) * L.in;
  for (uint32_t b = 0; b < nb; ++b)
    be_.mlp_backward_weights({N_, L.in, L.out, L.in, L.out, accumulate || b > 0 ? 1u : 0u, half_in ? kHalfIn : 0u},
                             delta.sub(size_t(b) * N_ * L.out, size_t(N_) * L.out),
                             half_in ? a_in.sub(b * in_count / 2, half_slots(in_count)) : a_in.sub(b * in_count, in_count), g);
}

void Mlp::backward(uint32_t nb, const View& in, const View* din, bool accumulate, const Scratch& s) {
  const uint32_t n = nb * N_;
  if (fused_) {
    // Every layer's delta in one dispatch, then each layer's weight gradient from it.
    const MlpFusedParams p = shape(n);
    const View w = fused_weights(p);
    be_.mlp_fused_backward(p, w, View(*acts_, 0, p.acts()), View(*deltas_, 0, p.deltas()),
                           din ? *din : View(*s.din, 0, size_t(n) * p.in_dim));
    // Every layer's weight gradient, each frame's sum in frame order, in one op.
    be_.mlp_fused_backward_weights({p, nb, accumulate ? 1u : 0u}, View(*deltas_, 0, p.deltas()),
                                   View(*acts_, 0, p.act_offset(p.depth)), in.sub(0, size_t(n) * p.in_dim),
                                   View(*store_.grads, layers_.front().offset, p.weights()));
    return;
  }
  View delta = top_delta(n);
  View spare(*s.delta_a), other(*s.delta_b);
  for (size_t l = layers_.size(); l-- > 0;) {
    const Layer& L = layers_[l];
    const View a_in = l > 0 ? out(l - 1, n) : in;
    const bool half_in = half_ && l > 0;  // the layer below's outputs, as halves
    weight_gradients(L, delta, a_in, nb, accumulate, half_in);
    if (l == 0 && !din) break;
    // The input's gradient, masked by the ReLU below (none below the first layer).
    be_.mlp_backward_data({n, L.in, L.out, L.in, L.out, l > 0 ? 1u : 0u, flags(l) & (kHalfIn | kHalfWeights)}, delta, weights(l),
                          a_in, l > 0 ? spare : *din);
    delta = spare;
    std::swap(spare, other);
  }
}

}  // namespace stinr
