#version 450
#extension GL_GOOGLE_include_directive : require
// conv2d: out[co][y][x] = b[co] + sum over (ci, ky, kx) ascending of W[co][ci][ky][kx]
// in[ci][r(s y + ky - p)][r(s x + kx - p)], reflection padding r (Conv2dParams in
// src/ops/udn_params.hpp). Mirrors cpu_ref::conv2d (src/cpu_ref/conv2d.cpp). Parity: exact
// (precise: every product and sum rounded on its own). Bindings: 0 in (cin planes of h x w),
// 1 weights (W, then b), 2 out (cout planes of oh x ow). One invocation per output element;
// not yet tiled in shared memory.
#include "common/stinr.glsl"
#include "common/conv2d.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer I { float inp[]; };
layout(std430, binding = 1) readonly buffer Wt { float w[]; };
layout(std430, binding = 2) writeonly buffer O { float outp[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint cin; uint cout; uint h; uint w; uint k; uint stride; uint accumulate;
} pc;

void main() {
  const uint t = stinr_index();
  if (t >= pc.total) return;
  const int H = int(pc.h), W = int(pc.w), K = int(pc.k), S = int(pc.stride), P = K / 2;
  const uint OH = (pc.h + pc.stride - 1u) / pc.stride, OW = (pc.w + pc.stride - 1u) / pc.stride;
  const uint taps = pc.cin * pc.k * pc.k;
  const uint co = t / (OH * OW);
  const int oy = int(t / OW % OH), ox = int(t % OW);
  precise float acc = w[pc.base1 + pc.cout * taps + co];
  for (uint ci = 0u; ci < pc.cin; ++ci)
    for (int ky = 0; ky < K; ++ky) {
      const uint row = pc.base0 + (ci * pc.h + uint(stinr_reflect(S * oy + ky - P, H))) * pc.w;
      for (int kx = 0; kx < K; ++kx) {
        precise float prod = w[pc.base1 + co * taps + (ci * pc.k + uint(ky)) * pc.k + uint(kx)] *
                             inp[row + uint(stinr_reflect(S * ox + kx - P, W))];
        acc = acc + prod;
      }
    }
  outp[pc.base2 + t] = acc;
}
