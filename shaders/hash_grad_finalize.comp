#version 450
#extension GL_GOOGLE_include_directive : require
// hash_grad_finalize: the hash-grid table gradient's fixed-point accumulator to floats, written or
// added into the gradient, and the accumulator zeroed (HashGradParams in src/ops/encoding_params.hpp).
// Mirrors cpu_ref::hash_grad_finalize (src/cpu_ref/hash_grid.cpp). Parity: exact (integer
// negation, two int-to-float conversions, which Vulkan and C++ round to nearest, a product by
// 2^32 and one sum, precise; a scaling by 2^-40).
// Bindings: 0 accum (2 uint words per value, read-write), 1 grad (read-write). One invocation
// per value.
#include "common/stinr.glsl"
#define STINR_PRECISE precise
#define STINR_OUT(T) out T
#include "common/hash_grid.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) buffer Acc { uint acc[]; };
layout(std430, binding = 1) buffer Grad { float grad[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; uint accumulate; } pc;

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  const uint w = pc.base0 + 2u * i;
  const float v = stinr_fixed_value(acc[w], acc[w + 1u]);
  acc[w] = 0u;
  acc[w + 1u] = 0u;
  precise float r = pc.accumulate != 0u ? grad[pc.base1 + i] + v : v;
  grad[pc.base1 + i] = r;
}
