#version 450
#extension GL_GOOGLE_include_directive : require
// crop: copies the top-left h x w of planes with src_h rows of src_stride floats into dense
// h x w planes. Mirrors cpu_ref::crop (src/cpu_ref/crop.cpp). Parity: exact (copies only).
// Bindings: 0 src (read), 1 dst (write). One invocation per dst float. local_size 256.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform PC { STINR_HEADER uint planes; uint h; uint w; uint src_h; uint src_stride; } pc;

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  const uint x = i % pc.w, r = i / pc.w;
  const uint y = r % pc.h, p = r / pc.h;
  dst[pc.base1 + i] = src[pc.base0 + (p * pc.src_h + y) * pc.src_stride + x];
}
