#version 450
#extension GL_GOOGLE_include_directive : require
// conv2d_backward_weights: dW[co][ci][ky][kx] = sum over (oy, ox) row-major of dout[co][oy][ox]
// in[ci][r(s oy + ky - p)][r(s ox + kx - p)], db[co] = sum of dout[co], written or added to the
// old gradient (Conv2dParams in src/ops/op_params.hpp). Mirrors cpu_ref::conv2d_backward_weights
// (src/cpu_ref/conv2d.cpp). Parity: exact (precise). Bindings: 0 dout, 1 in, 2 grad (W, then
// b). One invocation per weight or bias, each summing every output pixel: no atomics; not yet
// split over chunks of pixels (the MLP weight gradients' two passes would be).
#include "common/stinr.glsl"
#include "common/conv2d.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer D { float dout[]; };
layout(std430, binding = 1) readonly buffer I { float inp[]; };
layout(std430, binding = 2) buffer G { float grad[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint cin; uint cout; uint h; uint w; uint k; uint stride; uint accumulate;
} pc;

void main() {
  const uint t = stinr_index();
  if (t >= pc.total) return;
  const int H = int(pc.h), W = int(pc.w), K = int(pc.k), S = int(pc.stride), P = K / 2;
  const uint OH = (pc.h + pc.stride - 1u) / pc.stride, OW = (pc.w + pc.stride - 1u) / pc.stride;
  const uint taps = pc.cin * pc.k * pc.k, nw = pc.cout * taps;
  precise float acc = 0.0;
  if (t < nw) {
    const uint co = t / taps, rem = t % taps, ci = rem / (pc.k * pc.k);
    const int ky = int(rem / pc.k % pc.k), kx = int(rem % pc.k);
    for (uint oy = 0u; oy < OH; ++oy) {
      const uint row = pc.base1 + (ci * pc.h + uint(stinr_reflect(S * int(oy) + ky - P, H))) * pc.w;
      for (uint ox = 0u; ox < OW; ++ox) {
        precise float prod = dout[pc.base0 + (co * OH + oy) * OW + ox] * inp[row + uint(stinr_reflect(S * int(ox) + kx - P, W))];
        acc = acc + prod;
      }
    }
  } else {
    const uint d = pc.base0 + (t - nw) * OH * OW;
    for (uint i = 0u; i < OH * OW; ++i) acc = acc + dout[d + i];
  }
  if (pc.accumulate != 0u) {
    precise float s = grad[pc.base2 + t] + acc;
    grad[pc.base2 + t] = s;
  } else {
    grad[pc.base2 + t] = acc;
  }
}
