#version 450
#extension GL_GOOGLE_include_directive : require
// leaky_relu: y = x > 0 ? x : slope x (LeakyReluParams in src/ops/udn_params.hpp). Mirrors
// cpu_ref::leaky_relu (src/cpu_ref/udn_layers.cpp). Parity: exact (one product). Bindings:
// 0 x, 1 y. One invocation per element.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) writeonly buffer Y { float y[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; float slope; } pc;

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  const float v = x[pc.base0 + i];
  precise float s = pc.slope * v;
  y[pc.base1 + i] = v > 0.0 ? v : s;
}
