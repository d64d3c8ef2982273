#version 450
#extension GL_GOOGLE_include_directive : require
// crop: copies the top-left h x w of planes with src_h rows of src_stride floats into dense
// h x w planes. Mirrors cpu_ref::crop (src/cpu_ref/crop.cpp). Parity: exact (copies only).
// Bindings: 0 src (read), 1 dst (write). Grid: x < w, y < h, z = plane; local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform PC { STINR_HEADER uint planes; uint h; uint w; uint src_h; uint src_stride; } pc;

void main() {
  const uint x = gl_GlobalInvocationID.x, y = gl_GlobalInvocationID.y, p = gl_GlobalInvocationID.z;
  if (x >= pc.w || y >= pc.h) return;
  dst[pc.base1 + (p * pc.h + y) * pc.w + x] = src[pc.base0 + (p * pc.src_h + y) * pc.src_stride + x];
}
