#version 450
#extension GL_GOOGLE_include_directive : require
// admm_xspec: the ADMM's x-update in the Fourier domain (AdmmXspecParams in
// src/ops/admm_params.hpp): A = (A + conj(H) B) R, then B = H A, complex interleaved, R real.
// Mirrors cpu_ref::admm_xspec (src/cpu_ref/admm.cpp). Parity: exact (precise).
// Bindings: 0 A and 1 B (read/write), 2 H (read, complex), 3 R (read, real); H and R have
// kernel_planes planes. Grid: x < row, y < rows, z = plane; local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) buffer SA { float sa[]; };
layout(std430, binding = 1) buffer SB { float sb[]; };
layout(std430, binding = 2) readonly buffer H { float hk[]; };
layout(std430, binding = 3) readonly buffer R { float rk[]; };
layout(push_constant) uniform PC { STINR_HEADER uint planes; uint kernel_planes; uint row; uint rows; } pc;

void main() {
  const uint x = gl_GlobalInvocationID.x, y = gl_GlobalInvocationID.y, p = gl_GlobalInvocationID.z;
  if (x >= pc.row || y >= pc.rows) return;
  const uint k = y * pc.row + x, kp = p % pc.kernel_planes;
  const uint s = 2u * (p * pc.rows * pc.row + k);
  const uint hq = pc.base2 + 2u * (kp * pc.rows * pc.row + k);
  const float hr = hk[hq], hi = hk[hq + 1u];
  const float br = sb[pc.base1 + s], bi = sb[pc.base1 + s + 1u];
  const float rr = rk[pc.base3 + kp * pc.rows * pc.row + k];
  precise const float ar = (sa[pc.base0 + s] + (hr * br + hi * bi)) * rr;
  precise const float ai = (sa[pc.base0 + s + 1u] + (hr * bi - hi * br)) * rr;
  precise const float nbr = hr * ar - hi * ai;
  precise const float nbi = hr * ai + hi * ar;
  sa[pc.base0 + s] = ar;
  sa[pc.base0 + s + 1u] = ai;
  sb[pc.base1 + s] = nbr;
  sb[pc.base1 + s + 1u] = nbi;
}
