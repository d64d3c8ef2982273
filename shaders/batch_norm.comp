#version 450
#extension GL_GOOGLE_include_directive : require
// batch_norm: one image's per-channel statistics, then y = gamma ((x - mean) inv) + beta, and
// stats = (mean, inv, (gamma inv) / n) for the backward pass (BatchNormParams in
// src/ops/udn_params.hpp). Mirrors cpu_ref::batch_norm (src/cpu_ref/udn_layers.cpp). Parity:
// exact on lavapipe (its division and sqrt are correctly rounded), device-bounded elsewhere.
// Bindings: 0 x, 1 affine (gamma, beta), 2 y, 3 stats. One workgroup per channel, its sums
// over fixed chunks (common/batch_norm.glsl).
#include "common/stinr.glsl"
#include "common/batch_norm.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer A { float affine[]; };
layout(std430, binding = 2) writeonly buffer Y { float y[]; };
layout(std430, binding = 3) writeonly buffer S { float stats[]; };
layout(push_constant) uniform PC { STINR_HEADER uint channels; uint n; float eps; } pc;

void main() {
  if (stinr_index() >= pc.total) return;  // whole groups only: total is channels x 256
  const uint c = stinr_index() / BN_CHUNKS, j = gl_LocalInvocationID.x;
  uint i0, i1;
  bn_chunk(j, pc.n, i0, i1);
  const uint x0 = pc.base0 + c * pc.n, y0 = pc.base2 + c * pc.n;
  const float fn = float(pc.n);
  precise float s = 0.0;
  for (uint i = i0; i < i1; ++i) s = s + x[x0 + i];
  precise const float mean = bn_total(j, s, 0u) / fn;
  precise float q = 0.0;
  for (uint i = i0; i < i1; ++i) {
    precise const float d = x[x0 + i] - mean;
    q = q + d * d;
  }
  precise const float var = bn_total(j, q, 1u) / fn;
  precise const float inv = 1.0 / sqrt(var + pc.eps);
  const float gamma = affine[pc.base1 + c], beta = affine[pc.base1 + pc.channels + c];
  for (uint i = i0; i < i1; ++i) {
    precise const float xh = (x[x0 + i] - mean) * inv;
    precise const float o = gamma * xh + beta;
    y[y0 + i] = o;
  }
  if (j == 0u) {
    precise const float g = (gamma * inv) / fn;
    stats[pc.base3 + c] = mean;
    stats[pc.base3 + pc.channels + c] = inv;
    stats[pc.base3 + 2u * pc.channels + c] = g;
  }
}
