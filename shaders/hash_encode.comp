#version 450
#extension GL_GOOGLE_include_directive : require
// hash_encode: the multiresolution hash-grid encoding (HashEncodeParams in src/ops/encoding_params.hpp).
// Mirrors cpu_ref::hash_encode (src/cpu_ref/hash_grid.cpp); both take their arithmetic from
// common/hash_grid.glsl. Parity: exact (precise; each feature's corner sum in ascending order).
// Bindings: 0 in (n x dims, read), 1 table (read), 2 out (n rows, write).
// One invocation per (point, level), level fastest.
#include "common/stinr.glsl"
#define STINR_PRECISE precise
#define STINR_OUT(T) out T
#include "common/hash_grid.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer In { float inp[]; };
layout(std430, binding = 1) readonly buffer Table { float table[]; };
layout(std430, binding = 2) writeonly buffer Out { float outp[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint dims; uint levels; uint features; uint log2_size; uint base; float growth; float alpha; uint stride;
} pc;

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
  const uint o = pc.base2 + pt * W + l * F;
  for (uint j = 0u; j < F; ++j) {
    precise float acc = 0.0;
    for (uint k = 0u; k < (1u << D); ++k) {
      const uint e = L.first + stinr_grid_index(L, D, pc.log2_size, c0, c1, c2, k);
      precise float t = stinr_grid_weight(D, f0, f1, f2, k) * table[pc.base1 + e * F + j];
      acc = acc + t;
    }
    precise float v = lw * acc;
    outp[o + j] = v;
  }
}
