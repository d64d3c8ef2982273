#version 450
#extension GL_GOOGLE_include_directive : require
// encode_backward: the gradient of the sinusoidal encoding with respect to its input
// (EncodeParams in src/ops/encoding_params.hpp): dp = g[p] + sum_k w_k (g[sin] cos - g[cos] sin),
// k ascending, w_k = float(pi) 2^k. Mirrors cpu_ref::encode_backward (src/cpu_ref/encode.cpp).
// Parity: exact (precise; sin and cos from common/sincos_turns.glsl).
// Bindings: 0 in (n x dims, read), 1 grad_out (n x width, read), 2 grad_in (n x dims, write).
#include "common/stinr.glsl"
#define STINR_PRECISE precise
#define STINR_OUT(T) out T
#include "common/sincos_turns.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer In { float inp[]; };
layout(std430, binding = 1) readonly buffer G { float g[]; };
layout(std430, binding = 2) writeonly buffer GI { float gin[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; uint dims; uint levels; uint stride; float alpha; } pc;

float level_weight(float alpha, uint k) {
  precise const float a = alpha - float(k);
  return a < 0.0 ? 0.0 : (a > 1.0 ? 1.0 : a);
}

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  const uint D = pc.dims, W = pc.stride != 0u ? pc.stride : D * (1u + 2u * pc.levels), pt = i / D, d = i % D;
  const float v = inp[pc.base0 + i];
  const uint o = pc.base1 + pt * W;
  precise float acc = g[o + d];
  float half_ = 0.5, w = 3.14159265358979;
  for (uint k = 0u; k < pc.levels; ++k) {
    float s, c;
    precise float u = v * half_;
    stinr_sincos_turns(u, s, c);
    precise float term = g[o + D + 2u * (k * D + d)] * c - g[o + D + 2u * (k * D + d) + 1u] * s;
    precise float wterm = level_weight(pc.alpha, k) * term;
    acc = acc + w * wterm;
    half_ = half_ * 2.0;
    w = w * 2.0;
  }
  gin[pc.base2 + i] = acc;
}
