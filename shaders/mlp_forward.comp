#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_forward: one dense layer, out[n][j] = act(b[j] + sum_i W[j][i] in[n][i]) (MlpParams in
// src/ops/op_params.hpp), the sum in ascending i. Mirrors cpu_ref::mlp_forward
// (src/cpu_ref/mlp.cpp). Parity: exact (precise: every product and sum rounded on its own).
// fp16 (hflags, MlpParams::half): in, weights and out each fp32 or halves (common/half.glsl),
// widened exactly when staged and rounded once when stored; the sums stay fp32.
// Bindings: 0 in (n rows of in_stride), 1 weights (W out x in, then b), 2 out (n rows of
// out_stride).
// Tiled for a GPU: a workgroup of 16 x 16 invocations owns 64 points x 64 outputs, each
// invocation 4 points (ty + 16 a) x 4 consecutive outputs (4 tx + b) in registers. Slices of 16
// inputs of the points' rows and of the weights go through shared memory (loads coalesced along
// the rows), and the weights are read back as vec4. Every sum still runs over ascending i, one
// product and one sum at a time, only over the real inputs (no padding terms), so the bits are
// those of one invocation per output. Grid: x = ceil(out_dim / 64), y = ceil(n / 64) workgroups.
#include "common/stinr.glsl"
#include "common/half.glsl"
layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer In { uint inp[]; };
layout(std430, binding = 1) readonly buffer Wt { uint w[]; };
layout(std430, binding = 2) writeonly buffer Out { uint outp[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint out_dim; uint in_stride; uint out_stride; uint relu;
  uint hflags;  // 1 in, 2 weights, 4 out: stored as halves (kHalfIn, kHalfWeights, kHalfOut)
} pc;

// Element e of a view, fp32 or (flag set) halves.
float in_at(uint e) { return STINR_LOAD(inp, pc.base0, e, (HFLAGS & 1u) != 0u); }
float w_at(uint e) { return STINR_LOAD(w, pc.base1, e, (HFLAGS & 2u) != 0u); }

const uint TP = 64u, TJ = 64u, TK = 16u;
shared float xs[TP][TK + 1u];  // the points' inputs k0.. (padded row: no bank conflicts)
shared vec4 ws[TK][TJ / 4u];   // the weights W[j][k0 + k], 4 outputs a vec4

void main() {
  const uint tx = gl_LocalInvocationID.x, ty = gl_LocalInvocationID.y, t = ty * 16u + tx;
  const uint p0 = gl_WorkGroupID.y * TP, j0 = gl_WorkGroupID.x * TJ;
  precise float acc[4][4];
  for (uint b = 0u; b < 4u; ++b) {
    const uint j = min(j0 + 4u * tx + b, pc.out_dim - 1u);
    for (uint a = 0u; a < 4u; ++a) acc[a][b] = w_at(pc.out_dim * pc.in_dim + j);
  }
  for (uint k0 = 0u; k0 < pc.in_dim; k0 += TK) {
    const uint kn = min(TK, pc.in_dim - k0);
    // 256 invocations load 64 x 16 inputs and 16 x 64 weights, 4 values each.
    for (uint r = 0u; r < 4u; ++r) {
      const uint e = r * 256u + t, q = e / TK, k = e % TK;
      const uint pt = min(p0 + q, pc.n - 1u), kk = min(k0 + k, pc.in_dim - 1u);
      xs[q][k] = in_at(pt * pc.in_stride + kk);
      const uint jl = e / TK, kw = e % TK;  // weights: 64 outputs x 16 inputs, input fastest
      const uint j = min(j0 + jl, pc.out_dim - 1u);
      ws[kw][jl / 4u][jl % 4u] = w_at(j * pc.in_dim + min(k0 + kw, pc.in_dim - 1u));
    }
    barrier();
    for (uint k = 0u; k < kn; ++k) {
      const vec4 wv = ws[k][tx];
      for (uint a = 0u; a < 4u; ++a) {
        const float x = xs[ty + 16u * a][k];
        for (uint b = 0u; b < 4u; ++b) {
          precise float prod = wv[b] * x;
          acc[a][b] = acc[a][b] + prod;
        }
      }
    }
    barrier();
  }
  for (uint a = 0u; a < 4u; ++a) {
    const uint pt = p0 + ty + 16u * a;
    if (pt >= pc.n) continue;
    float v[4];
    for (uint b = 0u; b < 4u; ++b) {
      v[b] = acc[a][b];
      if (pc.relu != 0u && !(v[b] > 0.0)) v[b] = 0.0;
    }
    const uint e = pt * pc.out_stride + j0 + 4u * tx;
    if ((HFLAGS & 4u) != 0u) {  // two outputs a word (even widths and strides)
      for (uint b = 0u; b < 4u; b += 2u)
        if (j0 + 4u * tx + b < pc.out_dim) outp[pc.base2 + (e + b) / 2u] = stinr_pack2(v[b], v[b + 1u]);
      continue;
    }
    for (uint b = 0u; b < 4u; ++b)
      if (j0 + 4u * tx + b < pc.out_dim) outp[pc.base2 + e + b] = floatBitsToUint(v[b]);
  }
}
