#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_forward: one dense layer, out[n][j] = act(b[j] + sum_i W[j][i] in[n][i]) (MlpParams in
// src/backend/op_params.hpp), the sum in ascending i. Mirrors cpu_ref::mlp_forward
// (src/cpu_ref/mlp.cpp). Parity: exact (precise: every product and sum rounded on its own).
// Bindings: 0 in (n rows of in_stride), 1 weights (W out x in, then b), 2 out (n rows of
// out_stride). Grid: x < out_dim, y < n; local size 64 x 4 (the 64 outputs of a row of a
// workgroup read the same input values).
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) readonly buffer In { float inp[]; };
layout(std430, binding = 1) readonly buffer Wt { float w[]; };
layout(std430, binding = 2) writeonly buffer Out { float outp[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint out_dim; uint in_stride; uint out_stride; uint relu;
} pc;

void main() {
  const uint j = gl_GlobalInvocationID.x, n = gl_GlobalInvocationID.y;
  if (j >= pc.out_dim || n >= pc.n) return;
  const uint row = pc.base0 + n * pc.in_stride, wr = pc.base1 + j * pc.in_dim;
  precise float acc = w[pc.base1 + pc.out_dim * pc.in_dim + j];
  for (uint i = 0u; i < pc.in_dim; ++i) {
    precise float t = w[wr + i] * inp[row + i];
    acc = acc + t;
  }
  if (pc.relu != 0u && !(acc > 0.0)) acc = 0.0;
  outp[pc.base2 + n * pc.out_stride + j] = acc;
}
