#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_backward_weights, pass 1: dW[j][i] = sum_n dout[n][j] in[n][i], db[j] = sum_n dout[n][j]
// over one chunk of kMlpGradChunk points per workgroup z (chunk chunk0 + z), n ascending from
// zero (MlpGradParams in src/ops/op_params.hpp). Each chunk's partial goes to out at
// z * chunk_stride; the host adds the partials in chunk order with sum_partials (pass 2), or,
// when the op has one chunk, has it written straight into the gradient (chunk_stride 0, added
// to the old value when accumulate != 0). A deterministic reduction: each partial belongs to
// one invocation and is added in a fixed order, so no float atomics. Mirrors
// cpu_ref::mlp_backward_weights (src/cpu_ref/mlp.cpp). Parity: exact (precise).
// fp16 (hflags): `in` may be halves, widened exactly when staged; dout and the sums are fp32.
// Bindings: 0 dout, 1 in, 2 out (W then b, per chunk).
// Tiled: a workgroup of 16 x 16 owns 64 outputs j x 64 inputs i, each invocation 4 outputs
// (ty + 16 a) x 4 consecutive inputs (4 tx + b); the first tile's tx = 0 invocations also sum
// the bias's gradient (its input is 1 and d x 1 = d exactly: the same sums); slices of 32 points of dout and of the inputs go through
// shared memory (16 KiB, Vulkan's guaranteed minimum), the inputs read back as vec4. Grid: x = ceil(in_dim / 64), y =
// ceil(out_dim / 64), z = the chunks of this pass.
#include "common/stinr.glsl"
#include "common/half.glsl"
layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer D { float dout[]; };
layout(std430, binding = 1) readonly buffer A { uint act[]; };
layout(std430, binding = 2) buffer G { float grad[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint out_dim; uint in_stride; uint out_stride; uint accumulate;
  uint hflags;  // 1: `in` stored as halves
  uint chunk0; uint chunk_stride;  // the host's pass parameters (MlpGradPass in src/host/vk_backend.cpp)
} pc;

float act_at(uint e) { return STINR_LOAD(act, pc.base1, e, (HFLAGS & 1u) != 0u); }

const uint TJ = 64u, TI = 64u, TN = 32u, CHUNK = 256u;  // CHUNK: kMlpGradChunk, a multiple of TN
shared float ds[TN][TJ];  // dout[n0 + k][j0 + jl]
shared vec4 xs[TN][TI / 4u];   // in[n0 + k][i0 + il] (1 in the bias column), 4 inputs a vec4

void main() {
  const uint tx = gl_LocalInvocationID.x, ty = gl_LocalInvocationID.y, t = ty * 16u + tx;
  const uint i0 = gl_WorkGroupID.x * TI, j0 = gl_WorkGroupID.y * TJ;
  const bool first_tile = i0 == 0u && tx == 0u;  // also sums the bias's gradient
  precise float acc[4][4];
  for (uint a = 0u; a < 4u; ++a)
    for (uint b = 0u; b < 4u; ++b) acc[a][b] = 0.0;
  precise float bias[4] = float[4](0.0, 0.0, 0.0, 0.0);  // first_tile: db
  const uint p0 = (pc.chunk0 + gl_WorkGroupID.z) * CHUNK, p1 = min(pc.n, p0 + CHUNK);
  for (uint n0 = p0; n0 < p1; n0 += TN) {
    const uint kn = min(TN, p1 - n0);
    for (uint r = 0u; r < 8u; ++r) {  // TN x 64 values, 8 per invocation
      const uint e = r * 256u + t, k = e / 64u, l = e % 64u;  // TN points x 64 columns, columns fastest
      const uint pt = min(n0 + k, p1 - 1u);
      ds[k][l] = dout[pc.base0 + pt * pc.out_stride + min(j0 + l, pc.out_dim - 1u)];
      const uint i = i0 + l;
      xs[k][l / 4u][l % 4u] = act_at(pt * pc.in_stride + min(i, pc.in_dim - 1u));
    }
    barrier();
    for (uint k = 0u; k < kn; ++k) {
      const vec4 xv = xs[k][tx];
      for (uint a = 0u; a < 4u; ++a) {
        const float d = ds[k][ty + 16u * a];
        for (uint b = 0u; b < 4u; ++b) {
          precise float prod = d * xv[b];
          acc[a][b] = acc[a][b] + prod;
        }
        if (first_tile) bias[a] = bias[a] + d;  // d x 1 = d exactly
      }
    }
    barrier();
  }
  const uint obase = pc.base2 + gl_WorkGroupID.z * pc.chunk_stride;
  for (uint a = 0u; a < 4u; ++a) {
    const uint j = j0 + ty + 16u * a;
    if (j >= pc.out_dim) continue;
    for (uint b = 0u; b < 4u; ++b) {
      const uint i = i0 + 4u * tx + b;
      if (i >= pc.in_dim) continue;
      const uint g = obase + j * pc.in_dim + i;
      if (pc.accumulate != 0u) {
        precise float s = grad[g] + acc[a][b];
        grad[g] = s;
      } else {
        grad[g] = acc[a][b];
      }
    }
    if (first_tile) {
      const uint g = obase + pc.out_dim * pc.in_dim + j;
      if (pc.accumulate != 0u) {
        precise float s = grad[g] + bias[a];
        grad[g] = s;
      } else {
        grad[g] = bias[a];
      }
    }
  }
}
