#version 450
#extension GL_GOOGLE_include_directive : require
// encode: the INR's sinusoidal encoding (EncodeParams in src/ops/encoding_params.hpp).
// Mirrors cpu_ref::encode (src/cpu_ref/encode.cpp); sin and cos come from the source both
// share, common/sincos_turns.glsl. Parity: exact (precise; no built-in sin or cos).
// Bindings: 0 in (n x dims, read), 1 out (n x width, write). One invocation per coordinate.
#include "common/stinr.glsl"
#define STINR_PRECISE precise
#define STINR_OUT(T) out T
#include "common/sincos_turns.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer In { float inp[]; };
layout(std430, binding = 1) writeonly buffer Out { float outp[]; };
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
  outp[o + d] = v;
  float half_ = 0.5;
  for (uint k = 0u; k < pc.levels; ++k) {
    float s, c;
    precise float u = v * half_;
    stinr_sincos_turns(u, s, c);
    const float wk = level_weight(pc.alpha, k);
    precise float ws = wk * s;
    precise float wc = wk * c;
    outp[o + D + 2u * (k * D + d)] = ws;
    outp[o + D + 2u * (k * D + d) + 1u] = wc;
    half_ = half_ * 2.0;
  }
}
