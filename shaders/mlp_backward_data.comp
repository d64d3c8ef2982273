#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_backward_data: din[n][i] = sum_j W[j][i] dout[n][j] (ascending j, from 0), zeroed where
// relu != 0 and the layer's input a[n][i] <= 0 (MlpParams in src/ops/op_params.hpp).
// Mirrors cpu_ref::mlp_backward_data (src/cpu_ref/mlp.cpp). Parity: exact (precise).
// fp16 (hflags): the weights and the mask's activations may be halves; dout and din are fp32.
// Bindings: 0 dout (n rows of out_stride), 1 weights, 2 in (the layer's input, n rows of
// in_stride), 3 din (n rows of in_stride).
// Tiled as mlp_forward: a workgroup of 16 x 16 owns 64 points x 64 inputs, each invocation 4
// points (ty + 16 a) x 4 consecutive inputs (4 tx + b); slices of 16 outputs of dout and of W's
// rows (contiguous along i) go through shared memory, W read back as vec4. Each sum runs over
// the real outputs in ascending j, one product and one sum at a time: the bits of one
// invocation per element. Grid: x = ceil(in_dim / 64), y = ceil(n / 64) workgroups.
#include "common/stinr.glsl"
#include "common/half.glsl"
layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer D { float dout[]; };
layout(std430, binding = 1) readonly buffer Wt { uint w[]; };
layout(std430, binding = 2) readonly buffer A { uint act[]; };
layout(std430, binding = 3) writeonly buffer DI { float din[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint out_dim; uint in_stride; uint out_stride; uint relu;
  uint hflags;  // 1 the mask's activations, 2 the weights: stored as halves
} pc;

float w_at(uint e) { return STINR_LOAD(w, pc.base1, e, (HFLAGS & 2u) != 0u); }
float act_at(uint e) { return STINR_LOAD(act, pc.base2, e, (HFLAGS & 1u) != 0u); }

const uint TP = 64u, TI = 64u, TK = 16u;
shared float ds[TP][TK + 1u];  // the points' dout[j0 + k]
shared vec4 ws[TK][TI / 4u];   // W[j0 + k][i], 4 inputs a vec4

void main() {
  const uint tx = gl_LocalInvocationID.x, ty = gl_LocalInvocationID.y, t = ty * 16u + tx;
  const uint p0 = gl_WorkGroupID.y * TP, i0 = gl_WorkGroupID.x * TI;
  precise float acc[4][4];
  for (uint a = 0u; a < 4u; ++a)
    for (uint b = 0u; b < 4u; ++b) acc[a][b] = 0.0;
  for (uint k0 = 0u; k0 < pc.out_dim; k0 += TK) {
    const uint kn = min(TK, pc.out_dim - k0);
    for (uint r = 0u; r < 4u; ++r) {
      const uint e = r * 256u + t;
      const uint q = e / TK, k = e % TK;  // dout: 64 points x 16 outputs, outputs fastest
      ds[q][k] = dout[pc.base0 + min(p0 + q, pc.n - 1u) * pc.out_stride + min(k0 + k, pc.out_dim - 1u)];
      const uint kw = e / TI, il = e % TI;  // W: 16 rows x 64 inputs, inputs fastest
      ws[kw][il / 4u][il % 4u] = w_at(min(k0 + kw, pc.out_dim - 1u) * pc.in_dim + min(i0 + il, pc.in_dim - 1u));
    }
    barrier();
    for (uint k = 0u; k < kn; ++k) {
      const vec4 wv = ws[k][tx];
      for (uint a = 0u; a < 4u; ++a) {
        const float d = ds[ty + 16u * a][k];
        for (uint b = 0u; b < 4u; ++b) {
          precise float prod = wv[b] * d;
          acc[a][b] = acc[a][b] + prod;
        }
      }
    }
    barrier();
  }
  for (uint a = 0u; a < 4u; ++a) {
    const uint pt = p0 + ty + 16u * a;
    if (pt >= pc.n) continue;
    for (uint b = 0u; b < 4u; ++b) {
      const uint i = i0 + 4u * tx + b;
      if (i >= pc.in_dim) continue;
      const uint k = pt * pc.in_stride + i;
      float v = acc[a][b];
      if (pc.relu != 0u && !(act_at(k) > 0.0)) v = 0.0;
      din[pc.base3 + k] = v;
    }
  }
}
