#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_backward_data: din[n][i] = sum_j W[j][i] dout[n][j] (ascending j), zeroed where relu != 0
// and the layer's input a[n][i] <= 0 (MlpParams in src/backend/op_params.hpp). Mirrors
// cpu_ref::mlp_backward_data (src/cpu_ref/mlp.cpp). Parity: exact (precise).
// Bindings: 0 dout (n rows of out_stride), 1 weights, 2 in (the layer's input, n rows of
// in_stride), 3 din (n rows of in_stride). Grid: x < in_dim, y < n; local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) readonly buffer D { float dout[]; };
layout(std430, binding = 1) readonly buffer Wt { float w[]; };
layout(std430, binding = 2) readonly buffer A { float a[]; };
layout(std430, binding = 3) writeonly buffer DI { float din[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint out_dim; uint in_stride; uint out_stride; uint relu;
} pc;

void main() {
  const uint i = gl_GlobalInvocationID.x, n = gl_GlobalInvocationID.y;
  if (i >= pc.in_dim || n >= pc.n) return;
  const uint drow = pc.base0 + n * pc.out_stride;
  precise float acc = 0.0;
  for (uint j = 0u; j < pc.out_dim; ++j) {
    precise float t = w[pc.base1 + j * pc.in_dim + i] * dout[drow + j];
    acc = acc + t;
  }
  const uint k = n * pc.in_stride + i;
  if (pc.relu != 0u && !(a[pc.base2 + k] > 0.0)) acc = 0.0;
  din[pc.base3 + k] = acc;
}
