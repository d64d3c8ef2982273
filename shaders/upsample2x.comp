#version 450
#extension GL_GOOGLE_include_directive : require
// upsample2x: planes of h x w to 2h x 2w, bilinear with half-pixel centres, the sum over the
// row taps then the column taps of (wy wx) in[ry][rx] (UpsampleParams in src/ops/udn_params.hpp).
// Mirrors cpu_ref::upsample2x (src/cpu_ref/udn_layers.cpp). Parity: exact (the weights'
// products are exact; each product and sum rounded on its own, `precise`). Bindings: 0 in,
// 1 out. One invocation per output element.
#include "common/stinr.glsl"
#include "common/upsample.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer I { float inp[]; };
layout(std430, binding = 1) writeonly buffer O { float outp[]; };
layout(push_constant) uniform PC { STINR_HEADER uint planes; uint h; uint w; } pc;

void main() {
  const uint t = stinr_index();
  if (t >= pc.total) return;
  const uint W2 = 2u * pc.w, H2 = 2u * pc.h;
  const uint c = t / (H2 * W2);
  const int Y = int(t / W2 % H2), X = int(t % W2);
  int sy[2], sx[2];
  float wy[2], wx[2];
  stinr_taps(Y, int(pc.h), sy, wy);
  stinr_taps(X, int(pc.w), sx, wx);
  const uint plane = pc.base0 + c * pc.h * pc.w;
  precise float acc = 0.0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      precise float wt = wy[a] * wx[b];
      precise float prod = wt * inp[plane + uint(sy[a]) * pc.w + uint(sx[b])];
      acc = acc + prod;
    }
  outp[pc.base1 + t] = acc;
}
