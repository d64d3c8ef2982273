#version 450
#extension GL_GOOGLE_include_directive : require
// cmul: in place, spec[p][k] *= K[p % kernel_planes][k] (conj(K) when conjugate != 0), complex
// interleaved. Mirrors cpu_ref::cmul (src/cpu_ref/cmul.cpp). Parity: exact: re = sr*kr - si*ki,
// im = sr*ki + si*kr with every product rounded on its own (precise: no fused multiply-add).
// Bindings: 0 spec (read/write), 1 kernel (read). Grid: x < row, y < rows, z = plane (the one
// modulo, p % kernel_planes, is uniform over a workgroup); local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) buffer Spec { float spec[]; };
layout(std430, binding = 1) readonly buffer Kern { float kern[]; };
layout(push_constant) uniform PC { STINR_HEADER uint planes; uint kernel_planes; uint row; uint rows; uint conjugate; } pc;

void main() {
  const uint x = gl_GlobalInvocationID.x, y = gl_GlobalInvocationID.y, p = gl_GlobalInvocationID.z;
  if (x >= pc.row || y >= pc.rows) return;
  const uint k = y * pc.row + x;
  const uint s = pc.base0 + 2u * ((p * pc.rows) * pc.row + k);
  const uint q = pc.base1 + 2u * ((p % pc.kernel_planes) * pc.rows * pc.row + k);
  const float sr = spec[s], si = spec[s + 1u];
  const float kr = kern[q];
  precise const float ki = (pc.conjugate != 0u ? -1.0 : 1.0) * kern[q + 1u];
  precise const float re = sr * kr - si * ki;
  precise const float im = sr * ki + si * kr;
  spec[s] = re;
  spec[s + 1u] = im;
}
