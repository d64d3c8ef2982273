#version 450
#extension GL_GOOGLE_include_directive : require
// hash_encode_backward: dL/d(table) of the hash-grid encoding, added into a 64-bit fixed-point
// accumulator (HashEncodeParams in src/ops/encoding_params.hpp). Mirrors cpu_ref::hash_encode_backward
// (src/cpu_ref/hash_grid.cpp). Parity: exact: each contribution is rounded the same way on
// both faces (common/hash_grid.glsl) and integer sums do not depend on the order the atomics
// land in. The 64-bit add is two 32-bit atomics: the low word's carry goes into the high word.
// Bindings: 0 in (n x dims, read), 1 grad_out (n rows, read), 2 accum (2 uint words per table
// float, read-write). One invocation per (point, level).
#include "common/stinr.glsl"
#define STINR_PRECISE precise
#define STINR_OUT(T) out T
#include "common/hash_grid.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer In { float inp[]; };
layout(std430, binding = 1) readonly buffer G { float g[]; };
layout(std430, binding = 2) buffer Acc { uint acc[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint dims; uint levels; uint features; uint log2_size; uint base; float growth; float alpha; uint stride;
} pc;

void add64(uint word, uint lo, uint hi) {
  const uint old = atomicAdd(acc[word], lo);
  const uint carry = old + lo < old ? 1u : 0u;
  if (hi + carry != 0u) atomicAdd(acc[word + 1u], hi + carry);
}

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  const uint pt = i / pc.levels, l = i % pc.levels, D = pc.dims, F = pc.features;
  const uint W = pc.stride != 0u ? pc.stride : pc.levels * F;
  const StinrLevel L = stinr_grid_level(pc.base, pc.growth, pc.log2_size, D, l);
  uint c0, c1, c2 = 0u;
  float f0, f1, f2 = 0.0;
  bool in0, in1, in2;
  stinr_grid_cell(inp[pc.base0 + pt * D], L.res, c0, f0, in0);
  stinr_grid_cell(inp[pc.base0 + pt * D + 1u], L.res, c1, f1, in1);
  if (D == 3u) stinr_grid_cell(inp[pc.base0 + pt * D + 2u], L.res, c2, f2, in2);
  const float lw = stinr_grid_level_weight(pc.alpha, l);
  const uint o = pc.base1 + pt * W + l * F;
  for (uint k = 0u; k < (1u << D); ++k) {
    const uint e = L.first + stinr_grid_index(L, D, pc.log2_size, c0, c1, c2, k);
    const float w = stinr_grid_weight(D, f0, f1, f2, k);
    for (uint j = 0u; j < F; ++j) {
      precise float gl = lw * g[o + j];
      precise float c = gl * w;
      uint lo, hi;
      stinr_fixed_split(c, lo, hi);
      if (lo != 0u || hi != 0u) add64(pc.base2 + 2u * (e * F + j), lo, hi);
    }
  }
}
