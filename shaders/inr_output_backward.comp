#version 450
#extension GL_GOOGLE_include_directive : require
// inr_output_backward: dz[k][c] = dimg[c][k] * scale * s'(z), by kind
// (InrOutputParams in src/ops/op_params.hpp). Mirrors cpu_ref::inr_output_backward
// (src/cpu_ref/inr_output.cpp). Parity: exact. Bindings: 0 z, 1 dimg, 2 dz. One invocation per
// element of z. local_size 256.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Z { float z[]; };
layout(std430, binding = 1) readonly buffer DI { float dimg[]; };
layout(std430, binding = 2) writeonly buffer DZ { float dz[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; uint channels; float scale; uint kind; } pc;

void main() {
  const uint e = stinr_index();
  if (e >= pc.total) return;
  const uint k = e / pc.channels, c = e % pc.channels;
  const float x = z[pc.base0 + e];
  precise float d;
  if (pc.kind == 1u) {
    d = x > 0.0 ? pc.scale : 0.0;
  } else {
    precise const float q = 1.0 + x * x;
    precise const float r = sqrt(q);
    d = pc.kind == 2u ? (0.5 * pc.scale) * (1.0 + x / r) : (0.5 * pc.scale) / (q * r);
  }
  precise const float o = dimg[pc.base1 + c * pc.n + k] * d;
  dz[pc.base2 + e] = o;
}
