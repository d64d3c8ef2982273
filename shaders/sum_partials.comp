#version 450
#extension GL_GOOGLE_include_directive : require
// sum_partials: out[i] folds `parts` partial sums stored part after part, in ascending order,
// onto its old value when accumulate != 0 (SumPartialsParams in src/ops/op_params.hpp): the
// second pass of the chunked weight gradients. Mirrors cpu_ref::sum_partials
// (src/cpu_ref/sum_partials.cpp). Parity: exact (precise).
// Bindings: 0 parts (parts x n), 1 out. One invocation per output.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer P { float parts[]; };
layout(std430, binding = 1) buffer O { float outp[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; uint parts; uint accumulate; } pc;

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  precise float s = pc.accumulate != 0u ? outp[pc.base1 + i] : parts[pc.base0 + i];
  for (uint k = pc.accumulate != 0u ? 0u : 1u; k < pc.parts; ++k) s = s + parts[pc.base0 + k * pc.n + i];
  outp[pc.base1 + i] = s;
}
