// Mirrors shaders/mlp_fused_forward.comp, mlp_fused_backward.comp and
// mlp_fused_backward_weights.comp through the per-layer CPU kernels.
#include <cstdint>
#include <vector>

#include "cpu_ref/half.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

// The fused ops, layer by layer through the per-layer loops (cpu_ref/mlp.cpp): every element
// is the same sum, in the same order, as in the fused shaders. fp16 weights are widened once
// for the whole net (a layer's halves need not start a word).
void mlp_fused_forward(const MlpFusedParams& p, const float* in, const float* weights, float* acts) {
  std::vector<float> w;
  if (p.half) w = widened_halves(weights, p.weights());
  const float* x = in;
  for (uint32_t l = 0; l <= p.depth; ++l) {
    float* out = acts + p.act_offset(l);
    MlpParams lp = p.layer(l);
    lp.half &= ~kHalfWeights;
    mlp_forward(lp, x, (p.half ? w.data() : weights) + p.weight_offset(l), out);
    x = out;
  }
}

void mlp_fused_backward(const MlpFusedParams& p, const float* weights, const float* acts, float* deltas, float* din) {
  std::vector<float> w;
  if (p.half) w = widened_halves(weights, p.weights());
  for (uint32_t l = p.depth + 1; l-- > 0;) {
    MlpParams lp = p.layer(l);
    lp.relu = l > 0 ? 1u : 0u;  // mask by the ReLU of the layer below, if any
    lp.half &= kHalfIn;         // the mask is read as halves; weights widened above; gradients fp32
    const float* below = l > 0 ? acts + p.act_offset(l - 1) : nullptr;
    float* d = l > 0 ? deltas + p.delta_offset(l - 1) : din;
    mlp_backward_data(lp, deltas + p.delta_offset(l), (p.half ? w.data() : weights) + p.weight_offset(l), below, d);
  }
}

void mlp_fused_backward_weights(const MlpFusedGradParams& p, const float* deltas, const float* acts, const float* in,
                                float* grad) {
  // One mlp_backward_weights per layer and frame, in frame order: the same sums by construction.
  const MlpFusedParams& net = p.net;
  const size_t n = p.frame_points();
  for (uint32_t l = 0; l <= net.depth; ++l) {
    const uint32_t I = net.layer_in(l), J = net.layer_out(l);
    const bool half = net.half && l > 0;  // fp16 hidden layers: frame f's rows start at half f n I (I even)
    const float* a = l == 0 ? in : acts + net.act_offset(l - 1);
    for (uint32_t f = 0; f < p.frames; ++f)
      mlp_backward_weights({uint32_t(n), I, J, I, J, p.accumulate || f > 0 ? 1u : 0u, half ? kHalfIn : 0u},
                           deltas + net.delta_offset(l) + f * n * J, a + (half ? f * n * I / 2 : f * n * I),
                           grad + net.weight_offset(l));
  }
}

}  // namespace stinr::cpu_ref
