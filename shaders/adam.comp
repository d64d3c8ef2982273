#version 450
#extension GL_GOOGLE_include_directive : require
// adam: one Adam step with bias correction (AdamParams in src/ops/op_params.hpp):
// m = b1 m + (1 - b1) g; v = b2 v + (1 - b2) g g; p -= lr (m c1) / (sqrt(v c2) + eps).
// Mirrors cpu_ref::adam (src/cpu_ref/adam.cpp). Parity: exact (precise; sqrt and division
// correctly rounded on lavapipe). Bindings: 0 grad, 1 param, 2 m, 3 v. local_size 256.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer G { float grad[]; };
layout(std430, binding = 1) buffer P { float param[]; };
layout(std430, binding = 2) buffer M { float m[]; };
layout(std430, binding = 3) buffer V { float v[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; float lr; float b1; float b2; float eps; float c1; float c2; } pc;

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  precise const float omb1 = 1.0 - pc.b1;
  precise const float omb2 = 1.0 - pc.b2;
  const float g = grad[pc.base0 + i];
  precise const float mi = pc.b1 * m[pc.base2 + i] + omb1 * g;
  precise const float vi = pc.b2 * v[pc.base3 + i] + omb2 * (g * g);
  precise const float den = sqrt(vi * pc.c2) + pc.eps;
  precise const float pn = param[pc.base1 + i] - pc.lr * ((mi * pc.c1) / den);
  param[pc.base1 + i] = pn;
  m[pc.base2 + i] = mi;
  v[pc.base3 + i] = vi;
}
