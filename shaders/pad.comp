#version 450
#extension GL_GOOGLE_include_directive : require
// pad: zero-pads planes of src_h x src_w into rows of dst_stride floats, dst_h rows a plane.
// Mirrors cpu_ref::pad (src/cpu_ref/pad.cpp). Parity: exact (copies and zeros only).
// Bindings: 0 src (read), 1 dst (write). Grid: x < dst_stride, y < dst_h, z = plane;
// local size 64 x 4 (3-D grids need no integer division, which lavapipe does lane by lane).
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform PC { STINR_HEADER uint planes; uint src_h; uint src_w; uint dst_h; uint dst_stride; } pc;

void main() {
  const uint x = gl_GlobalInvocationID.x, y = gl_GlobalInvocationID.y, p = gl_GlobalInvocationID.z;
  if (x >= pc.dst_stride || y >= pc.dst_h) return;
  float v = 0.0;
  if (y < pc.src_h && x < pc.src_w) v = src[pc.base0 + (p * pc.src_h + y) * pc.src_w + x];
  dst[pc.base1 + (p * pc.dst_h + y) * pc.dst_stride + x] = v;
}
