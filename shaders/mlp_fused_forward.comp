#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_fused_forward: a whole MLP (MlpFusedParams in src/ops/op_params.hpp) in one dispatch,
// one invocation per point through every layer. Each layer's outputs are made 16 at a time in
// registers: for each input i the point's activation is loaded once and multiplies 16 weights
// whose addresses depend only on the loop (the same for every invocation: one load for a whole
// SIMD group on lavapipe, a broadcast on a GPU). Every layer's output goes to acts, which the
// backward pass needs and the next layer reads back (the invocation's own writes). Each element
// is mlp_forward's sum: b[j], then + W[j][i] x[i] for ascending i, each product and sum rounded
// on its own (precise), then the ReLU on hidden layers. Mirrors cpu_ref::mlp_fused_forward
// (src/cpu_ref/mlp_fused.cpp). Parity: exact.
// Bindings: 0 in (n x in_dim), 1 weights, 2 acts. Grid: one invocation per point.
// fp16 (hflags != 0, --precision fp16): the weights and the hidden layers' outputs are halves,
// each output rounded once when stored and read back widened, exactly as cpu_ref does.
#include "common/stinr.glsl"
#include "common/half.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer In { float inp[]; };
layout(std430, binding = 1) readonly buffer Wt { uint w[]; };
layout(std430, binding = 2) buffer Act { uint act[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint width; uint depth; uint out_dim; uint hflags;
} pc;

const uint C = 16u;  // outputs per pass

float w_at(uint e) { return STINR_LOAD(w, pc.base1, e, HFLAGS != 0u); }
// Region l of acts starts at float slot l * rs; element e of it (halves below the last layer).
uint region_slots() { return stinr_region_slots(pc.n, pc.width, HFLAGS != 0u); }
bool half_region(uint l) { return HFLAGS != 0u && l < pc.depth; }
float act_at(uint l, uint e) {
  const uint r = pc.base2 + l * region_slots();
  return STINR_LOAD(act, r, e, half_region(l));
}

void main() {
  const uint q = stinr_index();
  if (q >= pc.n) return;
  uint in_dim = pc.in_dim, woff = 0u;
  for (uint l = 0u; l <= pc.depth; ++l) {
    const bool last = l == pc.depth;
    const uint n_out = last ? pc.out_dim : pc.width;
    const uint xrow = q * in_dim, orow = q * n_out;  // this point's input row (in, then layer l - 1's), output row
    for (uint j0 = 0u; j0 < n_out; j0 += C) {
      precise float acc[C];
      for (uint c = 0u; c < C; ++c) acc[c] = j0 + c < n_out ? w_at(woff + n_out * in_dim + j0 + c) : 0.0;
      for (uint i = 0u; i < in_dim; ++i) {
        const float x = l == 0u ? inp[pc.base0 + xrow + i] : act_at(l - 1u, xrow + i);
        for (uint c = 0u; c < C; ++c) {
          const uint j = min(j0 + c, n_out - 1u);  // past the end: a valid, unused weight
          precise float t = w_at(woff + j * in_dim + i) * x;
          acc[c] = acc[c] + t;
        }
      }
      float v[C];
      for (uint c = 0u; c < C; ++c) v[c] = !last && !(acc[c] > 0.0) ? 0.0 : acc[c];
      const uint r = pc.base2 + l * region_slots();
      if (half_region(l)) {  // two outputs a word (the width is even)
        for (uint c = 0u; c < C && j0 + c < n_out; c += 2u) act[r + (orow + j0 + c) / 2u] = stinr_pack2(v[c], v[c + 1u]);
      } else {
        for (uint c = 0u; c < C && j0 + c < n_out; ++c) act[r + orow + j0 + c] = floatBitsToUint(v[c]);
      }
    }
    woff += n_out * (in_dim + 1u);
    in_dim = n_out;
  }
}
