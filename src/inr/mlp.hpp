#pragma once
// One MLP of the INR as a part: its layers (ReLU hidden layers, a linear last one) in a shared
// flat parameter buffer, and where their outputs live for the backward pass, either every
// layer's in one buffer for the fused whole-network kernels (mlp_fused_*) or one buffer per
// layer for a kernel per layer; with fp16 storage (half), the weights' half copy and the hidden
// outputs as halves. forward() keeps every activation (the context) that backward() consumes;
// both paths give the same bits. Weight gradients are summed per frame of `frame_points`
// points, in frame order, written or accumulated as asked.
#include <cstdint>
#include <vector>

#include "backend/backend.hpp"

namespace stinr {

// The flat buffers a model's parts share: parameters (each layer's W then b), their gradient,
// and the half copy of the weights (fp16 storage). `params` may be swapped for another buffer
// of the same layout (the parameter average) between passes.
struct ParamBuffers {
  BufferPtr params, grads, hparams;
};

class Mlp {
 public:
  struct Layer {
    uint32_t in, out;
    size_t offset;       // of W in the parameter buffer; b follows W
    bool relu;
    size_t hoffset = 0;  // half: the layer's half copy's first float slot (per-layer path)
  };
  // Scratch an MLP's backward pass borrows (shared between the model's MLPs): dL/d(input) when
  // the caller does not want it (fused path), and two layer gradients to alternate between
  // (per-layer path), each of at least points x the widest layer.
  struct Scratch {
    Buffer* din = nullptr;
    Buffer* delta_a = nullptr;
    Buffer* delta_b = nullptr;
  };

  Mlp(Backend& be, const ParamBuffers& store) : be_(be), store_(store) {}
  bool empty() const { return layers_.empty(); }
  // Appends a layer at `*offset` in the parameter buffer and advances it past the layer.
  void add_layer(uint32_t in, uint32_t out, bool relu, size_t* offset);
  // The outputs' buffers for up to `points` points at once, frames of `frame_points`: fused when
  // asked and the widths allow (else, or when one buffer would exceed the device's range, a
  // buffer per layer).
  void plan(uint32_t points, uint32_t frame_points, bool fused, bool half);
  // Where the half copy of the weights goes: from `*slot` on, advanced past it.
  void place_half(size_t* slot);

  void forward(uint32_t n, const View& in);
  // From dL/d(output) at top_delta(n): the weight gradients of nb frames (written, or added when
  // `accumulate`) and, when din is given, dL/d(input) there.
  void backward(uint32_t nb, const View& in, const View* din, bool accumulate, const Scratch& s);
  View output(uint32_t n) const { return out(layers_.size() - 1, n); }
  View top_delta(uint32_t n) const;

  const std::vector<Layer>& layers() const { return layers_; }
  bool fused() const { return fused_; }
  size_t first_offset() const { return layers_.front().offset; }
  size_t widest() const;  // the widest layer output (the per-layer path's scratch)
  size_t bytes() const;   // its own buffers (activations and their gradients)

 private:
  MlpFusedParams shape(uint32_t n) const;
  uint32_t flags(size_t l) const;
  bool half_out(size_t l) const { return half_ && l + 1 < layers_.size(); }  // hidden outputs
  View out(size_t l, uint32_t n) const;
  View weights(size_t l) const;
  View fused_weights(const MlpFusedParams& p) const;
  void pack_weights();
  void weight_gradients(const Layer& L, const View& delta, const View& a_in, uint32_t nb, bool accumulate, bool half_in);

  Backend& be_;
  const ParamBuffers& store_;
  uint32_t N_ = 0;
  std::vector<Layer> layers_;
  bool fused_ = false, half_ = false;
  size_t hoffset_ = 0;                 // half, fused: the half copy of all its weights
  BufferPtr acts_, deltas_;            // fused: every layer's output and its gradient
  std::vector<BufferPtr> layer_acts_;  // per layer
  BufferPtr top_;                      // per layer: dL/d(output)
};

}  // namespace stinr
