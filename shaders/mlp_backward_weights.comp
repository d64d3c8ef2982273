#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_backward_weights: dW[j][i] = sum_n dout[n][j] in[n][i], db[j] = sum_n dout[n][j], n
// ascending, added once to the old gradient when accumulate != 0 (MlpGradParams in
// src/backend/op_params.hpp). A deterministic reduction: each invocation owns one weight and
// sums the whole batch in order, so no float atomics and no partial sums whose order could
// vary. Mirrors cpu_ref::mlp_backward_weights (src/cpu_ref/mlp.cpp). Parity: exact (precise).
// Bindings: 0 dout, 1 in, 2 grad (W then b). Grid: x <= in_dim (x == in_dim: the bias),
// y < out_dim; local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) readonly buffer D { float dout[]; };
layout(std430, binding = 1) readonly buffer A { float a[]; };
layout(std430, binding = 2) buffer G { float grad[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint out_dim; uint in_stride; uint out_stride; uint accumulate;
} pc;

void main() {
  const uint i = gl_GlobalInvocationID.x, j = gl_GlobalInvocationID.y;
  if (i > pc.in_dim || j >= pc.out_dim) return;
  precise float acc = 0.0;
  if (i < pc.in_dim) {
    for (uint n = 0u; n < pc.n; ++n) {
      precise float t = dout[pc.base0 + n * pc.out_stride + j] * a[pc.base1 + n * pc.in_stride + i];
      acc = acc + t;
    }
  } else {
    for (uint n = 0u; n < pc.n; ++n) acc = acc + dout[pc.base0 + n * pc.out_stride + j];
  }
  const uint g = pc.base2 + (i < pc.in_dim ? j * pc.in_dim + i : pc.out_dim * pc.in_dim + j);
  if (pc.accumulate != 0u) {
    precise float s = grad[g] + acc;
    grad[g] = s;
  } else {
    grad[g] = acc;
  }
}
