#version 450
#extension GL_GOOGLE_include_directive : require
// upsample2x_backward: the adjoint of upsample2x, a gather: din[y][x] = sum over the output rows
// that read y (ascending, then tap order), then the columns likewise, of (wy wx) dout[Y][X]
// (UpsampleParams in src/ops/udn_params.hpp). Mirrors cpu_ref::upsample2x_backward
// (src/cpu_ref/udn_layers.cpp). Parity: exact (precise). Bindings: 0 dout, 1 din. One
// invocation per input element.
#include "common/stinr.glsl"
#include "common/upsample.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer D { float dout[]; };
layout(std430, binding = 1) writeonly buffer DI { float din[]; };
layout(push_constant) uniform PC { STINR_HEADER uint planes; uint h; uint w; } pc;

void main() {
  const uint t = stinr_index();
  if (t >= pc.total) return;
  const uint c = t / (pc.h * pc.w);
  const int y = int(t / pc.w % pc.h), x = int(t % pc.w);
  int oy[6], ox[6];
  float wy[6], wx[6];
  const int ny = stinr_readers(y, int(pc.h), oy, wy);
  const int nx = stinr_readers(x, int(pc.w), ox, wx);
  const uint plane = pc.base0 + c * 4u * pc.h * pc.w;
  precise float acc = 0.0;
  for (int a = 0; a < ny; ++a)
    for (int b = 0; b < nx; ++b) {
      precise float wt = wy[a] * wx[b];
      precise float prod = wt * dout[plane + uint(oy[a]) * 2u * pc.w + uint(ox[b])];
      acc = acc + prod;
    }
  din[pc.base1 + t] = acc;
}
