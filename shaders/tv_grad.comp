#version 450
#extension GL_GOOGLE_include_directive : require
// tv_grad: g += weight * dTV/dx of the smoothed isotropic TV of planes of width x height
// (TvGradParams in src/ops/op_params.hpp, which gives the formula). Mirrors cpu_ref::tv_grad
// (src/cpu_ref/tv_grad.cpp). Parity: exact on the reference devices (a sqrt and a division per
// term), device bound elsewhere. Bindings: 0 x, 1 g (read and written). One invocation per pixel.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) buffer G { float g[]; };
layout(push_constant) uniform PC { STINR_HEADER uint width; uint height; uint planes; float weight; float eps2; } pc;

// (dx + dy) / n, dx / n or dy / n at pixel (i, j) of the plane starting at `o` (which = 0, 1, 2).
float term(uint o, uint i, uint j, uint which) {
  const float c = x[pc.base0 + o + i * pc.width + j];
  precise const float dx = j + 1u < pc.width ? x[pc.base0 + o + i * pc.width + j + 1u] - c : 0.0;
  precise const float dy = i + 1u < pc.height ? x[pc.base0 + o + (i + 1u) * pc.width + j] - c : 0.0;
  precise const float q = (dx * dx + dy * dy) + pc.eps2;
  precise const float n = sqrt(q);
  precise const float t = which == 0u ? (dx + dy) / n : which == 1u ? dx / n : dy / n;
  return t;
}

void main() {
  const uint e = stinr_index();
  if (e >= pc.total) return;
  const uint plane = pc.width * pc.height, o = (e / plane) * plane, r = e % plane;
  const uint i = r / pc.width, j = r % pc.width;
  precise float d = -term(o, i, j, 0u);
  if (j > 0u) d = d + term(o, i, j - 1u, 1u);
  if (i > 0u) d = d + term(o, i - 1u, j, 2u);
  precise const float out_v = g[pc.base1 + e] + pc.weight * d;
  g[pc.base1 + e] = out_v;
}
