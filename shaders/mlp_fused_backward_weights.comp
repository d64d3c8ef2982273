#version 450
#extension GL_GOOGLE_include_directive : require
// mlp_fused_backward_weights, pass 1: every layer's weight gradient of a fused MLP in one
// dispatch, for `frames` frames of n points (MlpFusedGradParams in src/ops/op_params.hpp), over
// chunks of kMlpGradChunk points that start at each frame's first point: chunk g (g = chunk0 +
// the workgroup's z / (depth + 1)) is frame g / frame_chunks's chunk g % frame_chunks, and
// z % (depth + 1) the layer. Within it the tiles of mlp_backward_weights.comp (64 outputs x 64
// inputs, slices of 32 points in shared memory) sum the chunk's points in ascending order from
// zero into out at (z / (depth + 1)) * chunk_stride, every layer's W then b; the host adds the
// partials in chunk order with sum_partials (pass 2), or writes a lone chunk straight into the
// gradient (added to the old value when accumulate != 0): the bits of one mlp_backward_weights
// per layer and frame. Mirrors cpu_ref::mlp_fused_backward_weights (src/cpu_ref/mlp_fused.cpp).
// Parity: exact (precise).
// fp16 (hflags): the hidden layers' activations are halves; deltas and sums are fp32.
// Bindings: 0 deltas (the fused layout), 1 acts (the fused layout), 2 in (points x in_dim),
// 3 out (every layer's W then b, per chunk). Grid: x, y tiles of the widest layer, z = (depth +
// 1) x the chunks of this pass.
#include "common/stinr.glsl"
#include "common/half.glsl"
layout(local_size_x = 16, local_size_y = 16) in;
layout(std430, binding = 0) readonly buffer D { float deltas[]; };
layout(std430, binding = 1) readonly buffer Acts { uint acts[]; };
layout(std430, binding = 2) readonly buffer In { float inp[]; };
layout(std430, binding = 3) buffer G { float grad[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint n; uint in_dim; uint width; uint depth; uint out_dim; uint hflags; uint frames; uint accumulate;
  uint chunk0; uint chunk_stride;  // the host's pass parameters (MlpFusedGradPass in src/host/vk_backend.cpp)
} pc;

const uint TJ = 64u, TI = 64u, TN = 32u, CHUNK = 256u;  // CHUNK: kMlpGradChunk, a multiple of TN
shared float ds[TN][TJ];
shared vec4 xs[TN][TI / 4u];

// Layer l's input value at (point, column): the MLP's input, or the layer below's output.
// Layer l's input: `in` for the first, else the layer below's activations (halves when hflags).
float layer_in(uint l, uint pt, uint i, uint I) {
  if (l == 0u) return inp[pc.base2 + pt * I + i];
  const uint e = pt * I + i;
  return STINR_LOAD(acts, pc.base1 + (l - 1u) * stinr_region_slots(pc.n, pc.width, HFLAGS != 0u), e, HFLAGS != 0u);
}

void main() {
  const uint l = gl_WorkGroupID.z % (pc.depth + 1u), zc = gl_WorkGroupID.z / (pc.depth + 1u);
  const uint I = l == 0u ? pc.in_dim : pc.width, J = l == pc.depth ? pc.out_dim : pc.width;
  const uint i0 = gl_WorkGroupID.x * TI, j0 = gl_WorkGroupID.y * TJ;
  if (i0 >= I || j0 >= J) return;  // past this layer's edge: the whole workgroup
  uint woff = 0u;  // the layer's W in grad: the layers below's W and b
  for (uint k = 0u; k < l; ++k) woff += (k == pc.depth ? pc.out_dim : pc.width) * ((k == 0u ? pc.in_dim : pc.width) + 1u);
  const uint doff = pc.base0 + l * pc.n * pc.width, np = pc.n / pc.frames;
  const uint cpf = max((np + CHUNK - 1u) / CHUNK, 1u), g = pc.chunk0 + zc;  // chunks per frame; this chunk
  const uint in_frame = (g % cpf) * CHUNK;  // its first point in its frame
  const uint first = (g / cpf) * np + in_frame, cn = min(CHUNK, np - min(np, in_frame));  // in the batch; its points
  const uint tx = gl_LocalInvocationID.x, ty = gl_LocalInvocationID.y, t = ty * 16u + tx;
  const bool first_tile = i0 == 0u && tx == 0u;  // also sums the bias's gradient
  precise float acc[4][4];
  for (uint a = 0u; a < 4u; ++a)
    for (uint b = 0u; b < 4u; ++b) acc[a][b] = 0.0;
  precise float bias[4] = float[4](0.0, 0.0, 0.0, 0.0);  // first_tile: db
  for (uint n0 = 0u; n0 < cn; n0 += TN) {
    const uint kn = min(TN, cn - n0);
    for (uint r = 0u; r < 8u; ++r) {  // TN x 64 values, 8 per invocation
      const uint e = r * 256u + t, k = e / 64u, c = e % 64u;
      const uint pt = first + min(n0 + k, cn - 1u);
      ds[k][c] = deltas[doff + pt * J + min(j0 + c, J - 1u)];
      const uint i = i0 + c;
      xs[k][c / 4u][c % 4u] = layer_in(l, pt, min(i, I - 1u), I);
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
  const uint obase = pc.base3 + zc * pc.chunk_stride + woff;
  for (uint a = 0u; a < 4u; ++a) {
    const uint j = j0 + ty + 16u * a;
    if (j >= J) continue;
    for (uint b = 0u; b < 4u; ++b) {
      const uint i = i0 + 4u * tx + b;
      if (i >= I) continue;
      const uint o = obase + j * I + i;
      if (pc.accumulate != 0u) {
        precise float s = grad[o] + acc[a][b];
        grad[o] = s;
      } else {
        grad[o] = acc[a][b];
      }
    }
    if (first_tile) {
      const uint o = obase + J * I + j;
      if (pc.accumulate != 0u) {
        precise float s = grad[o] + bias[a];
        grad[o] = s;
      } else {
        grad[o] = bias[a];
      }
    }
  }
}
