#version 450
#extension GL_GOOGLE_include_directive : require
// motion_tv_grad: g += weight * dTVt/dx of the smoothed TV in time of `frames` blocks of
// `points` 2-vectors (MotionTvGradParams in src/ops/op_params.hpp, which gives the formula).
// Mirrors cpu_ref::motion_tv_grad (src/cpu_ref/motion_tv_grad.cpp). Parity: exact on the
// reference devices (a sqrt and two divisions per pair), device bound elsewhere. Bindings: 0 x,
// 1 g (read and written). One invocation per point of a frame, both components.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) buffer G { float g[]; };
layout(push_constant) uniform PC { STINR_HEADER uint points; uint frames; float weight; float eps2; } pc;

// a / n of the pair (f0, f0 + 1) at point i.
vec2 pair(uint f0, uint i) {
  const uint u = pc.base0 + 2u * (f0 * pc.points + i), v = pc.base0 + 2u * ((f0 + 1u) * pc.points + i);
  precise const float ax = x[v] - x[u];
  precise const float ay = x[v + 1u] - x[u + 1u];
  precise const float q = (ax * ax + ay * ay) + pc.eps2;
  precise const float n = sqrt(q);
  precise const vec2 t = vec2(ax / n, ay / n);
  return t;
}

void main() {
  const uint e = stinr_index();
  if (e >= pc.total) return;
  const uint f = e / pc.points, i = e % pc.points;
  precise float dx = 0.0;
  precise float dy = 0.0;
  if (f > 0u) {
    const vec2 t = pair(f - 1u, i);
    dx = dx + t.x;
    dy = dy + t.y;
  }
  if (f + 1u < pc.frames) {
    const vec2 t = pair(f, i);
    dx = dx - t.x;
    dy = dy - t.y;
  }
  precise const float gx = g[pc.base1 + 2u * e] + pc.weight * dx;
  precise const float gy = g[pc.base1 + 2u * e + 1u] + pc.weight * dy;
  g[pc.base1 + 2u * e] = gx;
  g[pc.base1 + 2u * e + 1u] = gy;
}
