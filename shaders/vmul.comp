#version 450
#extension GL_GOOGLE_include_directive : require
// vmul: y[i] = w[i] * y[i], the element-wise product (a diagonal operator: the measurement
// weights that leave saturated pixels out of a loss). Mirrors cpu_ref::vmul
// (src/cpu_ref/vmul.cpp). Parity: exact (one rounded product).
// Bindings: 0 w (read), 1 y (read/write). One invocation per element. local_size 256.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer W { float w[]; };
layout(std430, binding = 1) buffer Y { float y[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; } pc;

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  precise const float v = w[pc.base0 + i] * y[pc.base1 + i];
  y[pc.base1 + i] = v;
}
