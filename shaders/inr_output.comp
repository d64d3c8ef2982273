#version 450
#extension GL_GOOGLE_include_directive : require
// inr_output: img[c][k] = scale * s(z[k][c]), s the sigmoid-shaped map, ReLU or squareplus (InrOutputParams
// in src/ops/op_params.hpp): point-major network output to planar, non-negative images.
// Mirrors cpu_ref::inr_output (src/cpu_ref/inr_output.cpp). Parity: exact (sqrt and division
// are correctly rounded on lavapipe; the kernel check shows it). Bindings: 0 z, 1 img.
// One invocation per image element. local_size 256.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Z { float z[]; };
layout(std430, binding = 1) writeonly buffer I { float img[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; uint channels; float scale; uint kind; } pc;

void main() {
  const uint e = stinr_index();
  if (e >= pc.total) return;
  const uint c = e / pc.n, k = e % pc.n;
  const float x = z[pc.base0 + k * pc.channels + c];
  precise float s;
  if (pc.kind == 1u) {
    s = x > 0.0 ? x : 0.0;
  } else {
    precise const float r = sqrt(1.0 + x * x);
    s = pc.kind == 2u ? 0.5 * (x + r) : 0.5 + 0.5 * (x / r);
  }
  precise const float o = pc.scale * s;
  img[pc.base1 + e] = o;
}
