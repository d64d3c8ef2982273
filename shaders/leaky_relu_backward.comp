#version 450
#extension GL_GOOGLE_include_directive : require
// leaky_relu_backward: dx = x > 0 ? dy : slope dy, x the layer's input (LeakyReluParams in
// src/ops/udn_params.hpp). Mirrors cpu_ref::leaky_relu_backward (src/cpu_ref/udn_layers.cpp).
// Parity: exact. Bindings: 0 x, 1 dy, 2 dx. One invocation per element.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer DY { float dy[]; };
layout(std430, binding = 2) writeonly buffer DX { float dx[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; float slope; } pc;

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  const float d = dy[pc.base1 + i];
  precise float s = pc.slope * d;
  dx[pc.base2 + i] = x[pc.base0 + i] > 0.0 ? d : s;
}
