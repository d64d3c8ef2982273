#version 450
#extension GL_GOOGLE_include_directive : require
// hash_encode_backward_input: dL/d(coordinates) of the hash-grid encoding (HashEncodeParams in
// src/ops/encoding_params.hpp): per coordinate d, the sum over levels ascending of (w_l res_l / 2) x
// the sum over corners ascending of dc_k/du_d (sum_j g_j table[k][j]); no term outside [-1, 1].
// Mirrors cpu_ref::hash_encode_backward_input (src/cpu_ref/hash_grid.cpp). Parity: exact
// (precise; fixed order). Bindings: 0 in (n x dims, read), 1 table (read), 2 grad_out (n rows,
// read), 3 grad_in (n x dims, write). One invocation per point.
#include "common/stinr.glsl"
#define STINR_PRECISE precise
#define STINR_OUT(T) out T
#include "common/hash_grid.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer In { float inp[]; };
layout(std430, binding = 1) readonly buffer Table { float table[]; };
layout(std430, binding = 2) readonly buffer G { float g[]; };
layout(std430, binding = 3) writeonly buffer GI { float gin[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint dims; uint levels; uint features; uint log2_size; uint base; float growth; float alpha; uint stride;
} pc;

void main() {
  const uint pt = stinr_index();
  if (pt >= pc.total) return;
  const uint D = pc.dims, F = pc.features;
  const uint W = pc.stride != 0u ? pc.stride : pc.levels * F;
  precise float grad[3] = float[3](0.0, 0.0, 0.0);
  const float p0 = inp[pc.base0 + pt * D], p1 = inp[pc.base0 + pt * D + 1u], p2 = D == 3u ? inp[pc.base0 + pt * D + 2u] : 0.0;
  for (uint l = 0u; l < pc.levels; ++l) {
    const StinrLevel L = stinr_grid_level(pc.base, pc.growth, pc.log2_size, D, l);
    uint c[3] = uint[3](0u, 0u, 0u);
    float f[3] = float[3](0.0, 0.0, 0.0);
    bool inside[3] = bool[3](false, false, false);
    stinr_grid_cell(p0, L.res, c[0], f[0], inside[0]);
    stinr_grid_cell(p1, L.res, c[1], f[1], inside[1]);
    if (D == 3u) stinr_grid_cell(p2, L.res, c[2], f[2], inside[2]);
    const uint o = pc.base2 + pt * W + l * F;
    precise float s[3] = float[3](0.0, 0.0, 0.0);
    for (uint k = 0u; k < (1u << D); ++k) {
      const uint e = L.first + stinr_grid_index(L, D, pc.log2_size, c[0], c[1], c[2], k);
      precise float v = 0.0;
      for (uint j = 0u; j < F; ++j) {
        precise float t = g[o + j] * table[pc.base1 + e * F + j];
        v = v + t;
      }
      for (uint d = 0u; d < D; ++d) {
        precise float t = stinr_grid_dweight(D, f[0], f[1], f[2], k, d) * v;
        s[d] = s[d] + t;
      }
    }
    precise float half_res = 0.5 * float(L.res);
    precise float scale = stinr_grid_level_weight(pc.alpha, l) * half_res;
    for (uint d = 0u; d < D; ++d)
      if (inside[d]) {
        precise float t = scale * s[d];
        grad[d] = grad[d] + t;
      }
  }
  for (uint d = 0u; d < D; ++d) gin[pc.base3 + pt * D + d] = grad[d];
}
