#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_fused_backward: a whole MLP's data gradient (MlpFusedParams in src/ops/op_params.hpp)
// in one dispatch, one invocation per point, top down. From dL/d(last output) (deltas' last
// region) it writes every other region of deltas, dL/d(hidden layer l's output) masked by that
// layer's ReLU (acts > 0), and din. Each layer's input gradients are made 16 at a time in
// registers: for each output j the point's delta is loaded once and multiplies 16 weights whose
// addresses depend only on the loop (one load for a whole SIMD group). Each element is
// mlp_backward_data's sum: 0, then + W[j][i] d[j] for ascending j, each product and sum rounded
// on its own (precise). Mirrors cpu_ref::mlp_fused_backward (src/cpu_ref/mlp_fused.cpp). Parity: exact.
// Bindings: 0 weights, 1 acts, 2 deltas, 3 din (n x in_dim). Grid: one invocation per point.
// fp16 (hflags != 0): weights and the hidden layers' activations (the ReLU masks) are halves;
// the deltas stay fp32.
#include "common/stinr.glsl"
#include "common/half.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Wt { uint w[]; };
layout(std430, binding = 1) readonly buffer Act { uint act[]; };
layout(std430, binding = 2) buffer Del { float del[]; };
layout(std430, binding = 3) writeonly buffer DIn { float din[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint width; uint depth; uint out_dim; uint hflags;
} pc;

const uint C = 16u;  // inputs per pass

float w_at(uint e) { return STINR_LOAD(w, pc.base0, e, HFLAGS != 0u); }
// Element e of hidden layer l's activations (acts' region l).
float hidden_at(uint l, uint e) {
  return STINR_LOAD(act, pc.base1 + l * stinr_region_slots(pc.n, pc.width, HFLAGS != 0u), e, HFLAGS != 0u);
}

void main() {
  const uint q = stinr_index();
  if (q >= pc.n) return;
  const uint region = pc.n * pc.width;  // floats of one hidden layer's region of deltas
  uint woff = 0u;                       // the last layer's weights: after every hidden layer's
  for (uint l = 0u; l < pc.depth; ++l) woff += pc.width * ((l == 0u ? pc.in_dim : pc.width) + 1u);
  for (uint l = pc.depth + 1u; l-- > 0u;) {
    const uint n_out = l == pc.depth ? pc.out_dim : pc.width;
    const uint in_dim = l == 0u ? pc.in_dim : pc.width;
    const uint drow = pc.base2 + l * region + q * n_out;  // this layer's output gradient
    const uint below = (l - 1u) * region + q * pc.width;  // the layer below's row in deltas (l > 0)
    for (uint i0 = 0u; i0 < in_dim; i0 += C) {
      precise float acc[C];
      for (uint c = 0u; c < C; ++c) acc[c] = 0.0;
      for (uint j = 0u; j < n_out; ++j) {
        const float d = del[drow + j];
        for (uint c = 0u; c < C; ++c) {
          const uint i = min(i0 + c, in_dim - 1u);  // past the end: a valid, unused weight
          precise float t = w_at(woff + j * in_dim + i) * d;
          acc[c] = acc[c] + t;
        }
      }
      for (uint c = 0u; c < C; ++c) {
        const uint i = i0 + c;
        if (i >= in_dim) break;
        if (l > 0u) {
          // The ReLU of the layer below: its output is > 0 exactly where it passed.
          del[pc.base2 + below + i] = hidden_at(l - 1u, q * pc.width + i) > 0.0 ? acc[c] : 0.0;
        } else {
          din[pc.base3 + q * pc.in_dim + i] = acc[c];
        }
      }
    }
    if (l > 0u) woff -= pc.width * ((l == 1u ? pc.in_dim : pc.width) + 1u);  // layer l - 1's weights
  }
}
