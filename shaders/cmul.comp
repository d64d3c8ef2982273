#version 450
#extension GL_GOOGLE_include_directive : require
// cmul: in place, spec[p][k] *= K[p % kernel_planes][k] (conj(K) when conjugate != 0), complex
// interleaved. Mirrors cpu_ref::cmul (src/cpu_ref/cmul.cpp). Parity: exact: re = sr*kr - si*ki,
// im = sr*ki + si*kr with every product rounded on its own (precise: no fused multiply-add).
// Bindings: 0 spec (read/write), 1 kernel (read). One invocation per complex value.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) buffer Spec { float spec[]; };
layout(std430, binding = 1) readonly buffer Kern { float kern[]; };
layout(push_constant) uniform PC { STINR_HEADER uint planes; uint kernel_planes; uint plane_complex; uint conjugate; } pc;

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  const uint p = i / pc.plane_complex, k = i % pc.plane_complex;
  const uint s = pc.base0 + 2u * i, q = pc.base1 + 2u * ((p % pc.kernel_planes) * pc.plane_complex + k);
  const float sr = spec[s], si = spec[s + 1u];
  const float kr = kern[q];
  precise const float ki = (pc.conjugate != 0u ? -1.0 : 1.0) * kern[q + 1u];
  precise const float re = sr * kr - si * ki;
  precise const float im = sr * ki + si * kr;
  spec[s] = re;
  spec[s + 1u] = im;
}
