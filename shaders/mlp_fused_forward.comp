#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_fused_forward: a whole MLP (MlpFusedParams in src/backend/op_params.hpp) in one dispatch,
// one invocation per point through every layer. Each layer's outputs are made 16 at a time in
// registers: for each input i the point's activation is loaded once and multiplies 16 weights
// whose addresses depend only on the loop (the same for every invocation: one load for a whole
// SIMD group on lavapipe, a broadcast on a GPU). Every layer's output goes to acts, which the
// backward pass needs and the next layer reads back (the invocation's own writes). Each element
// is mlp_forward's sum: b[j], then + W[j][i] x[i] for ascending i, each product and sum rounded
// on its own (precise), then the ReLU on hidden layers. Mirrors cpu_ref::mlp_fused_forward
// (src/cpu_ref/mlp.cpp). Parity: exact.
// Bindings: 0 in (n x in_dim), 1 weights, 2 acts. Grid: one invocation per point.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer In { float inp[]; };
layout(std430, binding = 1) readonly buffer Wt { float w[]; };
layout(std430, binding = 2) buffer Act { float act[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint width; uint depth; uint out_dim;
} pc;

const uint C = 16u;  // outputs per pass

void main() {
  const uint q = stinr_index();
  if (q >= pc.n) return;
  uint in_dim = pc.in_dim, woff = pc.base1, aoff = pc.base2;
  bool from_input = true;
  uint xoff = pc.base0 + q * pc.in_dim;  // this point's input row: in, then the layer below's acts
  for (uint l = 0u; l <= pc.depth; ++l) {
    const bool last = l == pc.depth;
    const uint n_out = last ? pc.out_dim : pc.width;
    const uint orow = aoff + q * n_out;
    for (uint j0 = 0u; j0 < n_out; j0 += C) {
      precise float acc[C];
      for (uint c = 0u; c < C; ++c) acc[c] = j0 + c < n_out ? w[woff + n_out * in_dim + j0 + c] : 0.0;
      for (uint i = 0u; i < in_dim; ++i) {
        const float x = from_input ? inp[xoff + i] : act[xoff + i];
        for (uint c = 0u; c < C; ++c) {
          const uint j = min(j0 + c, n_out - 1u);  // past the end: a valid, unused weight
          precise float t = w[woff + j * in_dim + i] * x;
          acc[c] = acc[c] + t;
        }
      }
      for (uint c = 0u; c < C; ++c) {
        if (j0 + c >= n_out) break;
        float v = acc[c];
        if (!last && !(v > 0.0)) v = 0.0;
        act[orow + j0 + c] = v;
      }
    }
    woff += n_out * (in_dim + 1u);
    xoff = orow;
    from_input = false;
    aoff += pc.n * n_out;
    in_dim = n_out;
  }
}
