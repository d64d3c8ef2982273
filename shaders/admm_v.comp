#version 450
#extension GL_GOOGLE_include_directive : require
// admm_v: the ADMM's data split variable and its dual (AdmmVParams in
// src/ops/admm_params.hpp): xi += mu1 (Mx - v); v = (xi + mu1 Mx + C^T y) * div; then
// q = mu1 v - xi overwrites Mx (0 in the columns past nx). Mirrors cpu_ref::admm_v
// (src/cpu_ref/admm.cpp). Parity: exact (precise).
// Bindings: 0 Mx / q (read/write, rows of `stride`), 1 y (read, h x w per plane), 2 xi and
// 3 v (read/write, ny x nx per plane). Grid: x < stride, y < ny, z = plane; local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) buffer B { float mx[]; };
layout(std430, binding = 1) readonly buffer Y { float y[]; };
layout(std430, binding = 2) buffer XI { float xi[]; };
layout(std430, binding = 3) buffer V { float v[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint planes; uint ny; uint nx; uint stride; uint h; uint w; float mu1; float div_in; float div_out;
} pc;

void main() {
  const uint j = gl_GlobalInvocationID.x, i = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  if (j >= pc.stride || i >= pc.ny) return;
  const uint b = pc.base0 + (plane * pc.ny + i) * pc.stride + j;
  if (j >= pc.nx) {
    mx[b] = 0.0;
    return;
  }
  const uint d = plane * pc.ny * pc.nx + i * pc.nx + j;
  const float m = mx[b];
  precise const float e = xi[pc.base2 + d] + pc.mu1 * (m - v[pc.base3 + d]);
  const bool inside = i < pc.h && j < pc.w;
  const float cty = inside ? y[pc.base1 + (plane * pc.h + i) * pc.w + j] : 0.0;
  precise const float vn = ((e + pc.mu1 * m) + cty) * (inside ? pc.div_in : pc.div_out);
  precise const float q = pc.mu1 * vn - e;
  mx[b] = q;
  xi[pc.base2 + d] = e;
  v[pc.base3 + d] = vn;
}
