#version 450
#extension GL_GOOGLE_include_directive : require
// conv2d_backward_data: din[ci][y][x] = sum over (co, ky, kx) ascending, then over the padded
// rows and columns that reflect onto (y, x) ascending, of W[co][ci][ky][kx] dout[co][oy][ox]
// (Conv2dParams in src/ops/udn_params.hpp): a gather, no atomics. Mirrors
// cpu_ref::conv2d_backward_data (src/cpu_ref/conv2d.cpp). Parity: exact (precise).
// Bindings: 0 dout (cout planes of oh x ow), 1 weights, 2 din (cin planes of h x w). One
// invocation per input element.
#include "common/stinr.glsl"
#include "common/conv2d.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer D { float dout[]; };
layout(std430, binding = 1) readonly buffer Wt { float w[]; };
layout(std430, binding = 2) writeonly buffer DI { float din[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint cin; uint cout; uint h; uint w; uint k; uint stride; uint accumulate;
} pc;

void main() {
  const uint t = stinr_index();
  if (t >= pc.total) return;
  const int H = int(pc.h), W = int(pc.w), K = int(pc.k), S = int(pc.stride), P = K / 2;
  const int OH = (H + S - 1) / S, OW = (W + S - 1) / S;
  const uint taps = pc.cin * pc.k * pc.k;
  const uint ci = t / (pc.h * pc.w);
  const int y = int(t / pc.w % pc.h), x = int(t % pc.w);
  int ry[3], rx[3];
  const int ny = stinr_sources(y, H, P, (OH - 1) * S + K - 1 - P, ry);
  const int nx = stinr_sources(x, W, P, (OW - 1) * S + K - 1 - P, rx);
  precise float acc = 0.0;
  for (uint co = 0u; co < pc.cout; ++co)
    for (int ky = 0; ky < K; ++ky)
      for (int kx = 0; kx < K; ++kx) {
        const float wv = w[pc.base1 + co * taps + (ci * pc.k + uint(ky)) * pc.k + uint(kx)];
        for (int a = 0; a < ny; ++a) {
          const int ty = ry[a] + P - ky;
          if (ty < 0 || ty % S != 0 || ty / S >= OH) continue;
          for (int b = 0; b < nx; ++b) {
            const int tx = rx[b] + P - kx;
            if (tx < 0 || tx % S != 0 || tx / S >= OW) continue;
            precise float prod = wv * dout[pc.base0 + (co * uint(OH) + uint(ty / S)) * uint(OW) + uint(tx / S)];
            acc = acc + prod;
          }
        }
      }
  din[pc.base2 + t] = acc;
}
