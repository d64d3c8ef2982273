#version 450
#extension GL_GOOGLE_include_directive : require
// conv2d_backward_weights, pass 1: one chunk of output rows' partial of dW[co][ci][ky][kx] =
// sum of dout[co][oy][ox] in[ci][r(s oy + ky - p)][r(s ox + kx - p)] and db[co] = sum of
// dout[co] (Conv2dParams in src/ops/udn_params.hpp, its chunks). Mirrors cpu_ref::conv2d_backward_weights
// (src/cpu_ref/conv2d.cpp). Parity: exact (precise). Bindings: 0 dout, 1 in, 2 grad (W, then
// b) or, with several chunks, the partials (chunk after chunk, parts_stride apart; sum_partials
// folds them). One invocation per (chunk, weight or bias), each summing its chunk's rows: no
// atomics, at most about kConvGradChunk iterations each.
#include "common/stinr.glsl"
#include "common/conv2d.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer D { float dout[]; };
layout(std430, binding = 1) readonly buffer I { float inp[]; };
layout(std430, binding = 2) buffer G { float grad[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint cin; uint cout; uint h; uint w; uint k; uint stride; uint accumulate;
  uint chunk0; uint parts_stride;
} pc;

void main() {
  const uint e = stinr_index();
  if (e >= pc.total) return;
  const int H = int(pc.h), W = int(pc.w), K = int(pc.k), S = int(pc.stride), P = K / 2;
  const uint OH = (pc.h + pc.stride - 1u) / pc.stride, OW = (pc.w + pc.stride - 1u) / pc.stride;
  const uint taps = pc.cin * pc.k * pc.k, nw = pc.cout * taps, nt = nw + pc.cout;
  const uint t = e % nt, chunk = pc.chunk0 + e / nt;
  const uint rows = OW >= 4096u ? 1u : 4096u / OW;  // Conv2dParams::grad_rows (kConvGradChunk)
  const uint r0 = chunk * rows, r1 = min(r0 + rows, OH);
  precise float acc = 0.0;
  if (t < nw) {
    const uint co = t / taps, rem = t % taps, ci = rem / (pc.k * pc.k);
    const int ky = int(rem / pc.k % pc.k), kx = int(rem % pc.k);
    for (uint oy = r0; oy < r1; ++oy) {
      const uint row = pc.base1 + (ci * pc.h + uint(stinr_reflect(S * int(oy) + ky - P, H))) * pc.w;
      for (uint ox = 0u; ox < OW; ++ox) {
        precise float prod = dout[pc.base0 + (co * OH + oy) * OW + ox] * inp[row + uint(stinr_reflect(S * int(ox) + kx - P, W))];
        acc = acc + prod;
      }
    }
  } else {
    const uint d = pc.base0 + (t - nw) * OH * OW;
    for (uint i = r0 * OW; i < r1 * OW; ++i) acc = acc + dout[d + i];
  }
  const uint o = pc.base2 + (chunk - pc.chunk0) * pc.parts_stride + t;
  if (pc.accumulate != 0u) {
    precise float s = grad[o] + acc;
    grad[o] = s;
  } else {
    grad[o] = acc;
  }
}
