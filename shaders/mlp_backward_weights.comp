#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_backward_weights: dW[j][i] = sum_n dout[n][j] in[n][i], db[j] = sum_n dout[n][j], n
// ascending, added once to the old gradient when accumulate != 0 (MlpGradParams in
// src/backend/op_params.hpp). A deterministic reduction: each invocation owns input i (i ==
// in_dim: the bias, whose input is 1 and x * 1 = x exactly) for a block of 16 outputs j and sums
// the whole batch in order, so no float atomics and no partial sums whose order could vary. The
// block is the workgroup's, so the dout loads have addresses the same for every invocation (one
// load for a SIMD group on lavapipe, a broadcast on a GPU) and each in[n][i] is loaded once for
// 16 products. Mirrors cpu_ref::mlp_backward_weights (src/cpu_ref/mlp.cpp). Parity: exact
// (precise).
// Bindings: 0 dout, 1 in, 2 grad (W then b). Grid: workgroups of 256 invocations, (x: inputs
// 256 at a time, y: blocks of 16 outputs).
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) readonly buffer D { float dout[]; };
layout(std430, binding = 1) readonly buffer A { float a[]; };
layout(std430, binding = 2) buffer G { float grad[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint out_dim; uint in_stride; uint out_stride; uint accumulate;
} pc;

const uint C = 16u;  // outputs per invocation

void main() {
  const uint i = gl_WorkGroupID.x * 256u + gl_LocalInvocationIndex;
  const uint j0 = gl_WorkGroupID.y * C;
  if (i > pc.in_dim) return;
  precise float acc[C];
  for (uint c = 0u; c < C; ++c) acc[c] = 0.0;
  for (uint n = 0u; n < pc.n; ++n) {
    const float x = i < pc.in_dim ? a[pc.base1 + n * pc.in_stride + i] : 1.0;
    const uint drow = pc.base0 + n * pc.out_stride;
    for (uint c = 0u; c < C; ++c) {
      const uint j = min(j0 + c, pc.out_dim - 1u);  // past the end: a valid, unused value
      precise float t = dout[drow + j] * x;
      acc[c] = acc[c] + t;
    }
  }
  for (uint c = 0u; c < C; ++c) {
    const uint j = j0 + c;
    if (j >= pc.out_dim) break;
    const uint g = pc.base2 + (i < pc.in_dim ? j * pc.in_dim + i : pc.out_dim * pc.in_dim + j);
    if (pc.accumulate != 0u) {
      precise float s = grad[g] + acc[c];
      grad[g] = s;
    } else {
      grad[g] = acc[c];
    }
  }
}
