#version 450
#extension GL_GOOGLE_include_directive : require
// pack_half: word k of out = (half(in[2k]), half(in[2k + 1])), 0 in the high half past n
// (PackHalfParams in src/ops/op_params.hpp): the INR's fp16 weights, once per forward pass.
// Mirrors cpu_ref::pack_half (src/cpu_ref/pack_half.cpp). Parity: exact on every device (the
// rounding is integer arithmetic, common/half.glsl; the check feeds it ties, subnormals,
// fp32 subnormals and values past the half range).
// Bindings: 0 in (n floats), 1 out ((n + 1) / 2 words). One invocation per word.
#include "common/stinr.glsl"
#include "common/half.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer I { float inp[]; };
layout(std430, binding = 1) writeonly buffer O { uint outp[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; } pc;

void main() {
  const uint k = stinr_index();
  if (k >= pc.total) return;
  const float hi = 2u * k + 1u < pc.n ? inp[pc.base0 + 2u * k + 1u] : 0.0;
  outp[pc.base1 + k] = stinr_pack2(inp[pc.base0 + 2u * k], hi);
}
