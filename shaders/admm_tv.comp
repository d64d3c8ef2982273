#version 450
#extension GL_GOOGLE_include_directive : require
// admm_tv: the ADMM's TV dual and split-variable updates (AdmmTvParams in
// src/ops/admm_params.hpp): with d = Psi x (circular forward differences),
// eta += mu2 (d - u), then u = soft(d + eta * inv_mu2, thresh). Mirrors cpu_ref::admm_tv
// (src/cpu_ref/admm.cpp). Parity: exact (every operation rounded on its own: precise).
// Bindings: 0 x (read, rows of `stride`), 1 u (read/write, 2 planes per plane), 2 eta (read/
// write, 2 planes per plane). Each pixel writes only its own u and eta. Grid: x < nx, y < ny,
// z = plane; local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) buffer U { float u[]; };
layout(std430, binding = 2) buffer E { float eta[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint planes; uint ny; uint nx; uint stride; float mu2; float inv_mu2; float thresh;
} pc;

float soft(float t, float c) {
  precise const float a = abs(t) - c;
  const float m = a > 0.0 ? a : 0.0;
  return t < 0.0 ? -m : m;
}

void main() {
  const uint j = gl_GlobalInvocationID.x, i = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  if (j >= pc.nx || i >= pc.ny) return;
  const uint n = pc.ny * pc.nx, k = i * pc.nx + j;
  const uint down = i + 1u < pc.ny ? i + 1u : 0u, right = j + 1u < pc.nx ? j + 1u : 0u;
  const uint X0 = pc.base0 + plane * pc.ny * pc.stride;
  const uint U0 = pc.base1 + 2u * plane * n, E0 = pc.base2 + 2u * plane * n;
  const float xc = x[X0 + i * pc.stride + j];
  precise const float d0 = x[X0 + down * pc.stride + j] - xc;
  precise const float d1 = x[X0 + i * pc.stride + right] - xc;
  precise const float e0 = eta[E0 + k] + pc.mu2 * (d0 - u[U0 + k]);
  precise const float e1 = eta[E0 + n + k] + pc.mu2 * (d1 - u[U0 + n + k]);
  precise const float t0 = d0 + e0 * pc.inv_mu2;
  precise const float t1 = d1 + e1 * pc.inv_mu2;
  u[U0 + k] = soft(t0, pc.thresh);
  u[U0 + n + k] = soft(t1, pc.thresh);
  eta[E0 + k] = e0;
  eta[E0 + n + k] = e1;
}
