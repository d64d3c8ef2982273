#version 450
#extension GL_GOOGLE_include_directive : require
// batch_norm_backward: dgamma = sum dy xh and dbeta = sum dy into grad, then dy is overwritten
// by dx = ((gamma inv) / n) ((n dy - dbeta) - xh dgamma), xh = (x - mean) inv
// (BatchNormParams in src/ops/udn_params.hpp). Mirrors cpu_ref::batch_norm_backward
// (src/cpu_ref/udn_layers.cpp). Parity: exact (products and sums only, under precise).
// Bindings: 0 x, 1 stats (mean, inv, (gamma inv) / n), 2 grad, 3 dy (in: dL/dy, out: dL/dx). One
// workgroup per channel over fixed chunks (common/batch_norm.glsl); each invocation reads its
// chunk's dy before the barriers and overwrites only that chunk after them.
#include "common/stinr.glsl"
#include "common/batch_norm.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer S { float stats[]; };
layout(std430, binding = 2) writeonly buffer G { float grad[]; };
layout(std430, binding = 3) buffer D { float dy[]; };
layout(push_constant) uniform PC { STINR_HEADER uint channels; uint n; float eps; } pc;

void main() {
  if (stinr_index() >= pc.total) return;  // whole groups only: total is channels x 256
  const uint c = stinr_index() / BN_CHUNKS, j = gl_LocalInvocationID.x;
  uint i0, i1;
  bn_chunk(j, pc.n, i0, i1);
  const uint x0 = pc.base0 + c * pc.n, d0 = pc.base3 + c * pc.n;
  const float mean = stats[pc.base1 + c], inv = stats[pc.base1 + pc.channels + c];
  const float g = stats[pc.base1 + 2u * pc.channels + c];
  precise float sd = 0.0, sx = 0.0;
  for (uint i = i0; i < i1; ++i) {
    precise const float xh = (x[x0 + i] - mean) * inv;
    const float d = dy[d0 + i];
    sx = sx + d * xh;
    sd = sd + d;
  }
  const float tx = bn_total(j, sx, 0u);
  const float td = bn_total(j, sd, 1u);
  if (j == 0u) {
    grad[pc.base2 + c] = tx;
    grad[pc.base2 + pc.channels + c] = td;
  }
  const float fn = float(pc.n);
  for (uint i = i0; i < i1; ++i) {
    precise const float xh = (x[x0 + i] - mean) * inv;
    precise const float o = g * ((fn * dy[d0 + i] - td) - xh * tx);
    dy[d0 + i] = o;
  }
}
