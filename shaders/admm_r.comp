#version 450
#extension GL_GOOGLE_include_directive : require
// admm_r: the ADMM's non-negativity split, its dual, and the right-hand side of the x-update
// (AdmmRParams in src/ops/admm_params.hpp): rho += mu3 (x - w); w = max(rho inv_mu3 + x, 0)
// (or (mu3 x + rho) wdiv); r = (mu3 w - rho) + Psi^T(mu2 u - eta) overwrites x (0 in the
// columns past nx). Mirrors cpu_ref::admm_r (src/cpu_ref/admm.cpp). Parity: exact (precise).
// Bindings: 0 x / r (read/write, rows of `stride`; each pixel reads only its own x), 1 u and
// 2 eta (read, 2 planes per plane), 3 w and rho (read/write, 2 planes per plane).
// Grid: x < stride, y < ny, z = plane; local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) buffer A { float x[]; };
layout(std430, binding = 1) readonly buffer U { float u[]; };
layout(std430, binding = 2) readonly buffer E { float eta[]; };
layout(std430, binding = 3) buffer W { float wr[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint planes; uint ny; uint nx; uint stride; uint nonneg; float mu2; float mu3; float inv_mu3; float wdiv;
} pc;

void main() {
  const uint j = gl_GlobalInvocationID.x, i = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  if (j >= pc.stride || i >= pc.ny) return;
  const uint a = pc.base0 + (plane * pc.ny + i) * pc.stride + j;
  if (j >= pc.nx) {
    x[a] = 0.0;
    return;
  }
  const uint n = pc.ny * pc.nx, k = i * pc.nx + j;
  const uint up = i > 0u ? i - 1u : pc.ny - 1u, left = j > 0u ? j - 1u : pc.nx - 1u;
  const uint U0 = pc.base1 + 2u * plane * n, E0 = pc.base2 + 2u * plane * n, W0 = pc.base3 + 2u * plane * n;
  const float x0 = x[a];
  precise const float rho = wr[W0 + n + k] + pc.mu3 * (x0 - wr[W0 + k]);
  float w;
  if (pc.nonneg != 0u) {
    precise const float t = rho * pc.inv_mu3 + x0;
    w = t > 0.0 ? t : 0.0;
  } else {
    precise const float t = (pc.mu3 * x0 + rho) * pc.wdiv;
    w = t;
  }
  const uint ku = up * pc.nx + j, kl = i * pc.nx + left;
  precise const float a_here = pc.mu2 * u[U0 + k] - eta[E0 + k];
  precise const float a_up = pc.mu2 * u[U0 + ku] - eta[E0 + ku];
  precise const float b_here = pc.mu2 * u[U0 + n + k] - eta[E0 + n + k];
  precise const float b_left = pc.mu2 * u[U0 + n + kl] - eta[E0 + n + kl];
  precise const float psit = (a_up - a_here) + (b_left - b_here);
  precise const float r = (pc.mu3 * w - rho) + psit;
  x[a] = r;
  wr[W0 + k] = w;
  wr[W0 + n + k] = rho;
}
