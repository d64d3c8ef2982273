#version 450
#extension GL_GOOGLE_include_directive : require
// axpby: y[i] = a * x[i] + b * y[i]. Mirrors cpu_ref::axpby (src/cpu_ref/axpby.cpp).
// Parity: exact (two rounded products, one rounded sum; precise forbids contraction).
// Bindings: 0 x (read), 1 y (read/write). One invocation per element. local_size 256.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) buffer Y { float y[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; float a; float b; } pc;

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  precise const float v = pc.a * x[pc.base0 + i] + pc.b * y[pc.base1 + i];
  y[pc.base1 + i] = v;
}
