#version 450
#extension GL_GOOGLE_include_directive : require
// fgp_primal: x = P_C(b - lambda L(p, q)), the primal half of an FGP iteration (FgpPrimalParams
// in src/ops/op_params.hpp). Mirrors cpu_ref::fgp_primal (src/cpu_ref/fgp.cpp).
// Parity: exact (one product, fixed-order sums, a comparison; precise forbids contraction).
// Bindings: 0 b (read), 1 dual (read: p plane then q plane per image plane), 2 x (write).
// Grid: x < w, y < h, z = plane; local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) readonly buffer B { float b[]; };
layout(std430, binding = 1) readonly buffer D { float dual[]; };
layout(std430, binding = 2) writeonly buffer X { float x[]; };
layout(push_constant) uniform PC { STINR_HEADER uint planes; uint h; uint w; uint nonneg; float lambda; } pc;

void main() {
  const uint j = gl_GlobalInvocationID.x, i = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  if (j >= pc.w || i >= pc.h) return;
  const uint hw = pc.h * pc.w, k = i * pc.w + j;
  const uint P = pc.base1 + 2u * plane * hw, Q = P + hw;
  precise float l = (i + 1u < pc.h ? dual[P + k] : 0.0) + (j + 1u < pc.w ? dual[Q + k] : 0.0);
  if (i > 0u) l = l - dual[P + k - pc.w];
  if (j > 0u) l = l - dual[Q + k - 1u];
  precise float v = b[pc.base0 + plane * hw + k] - pc.lambda * l;
  if (pc.nonneg != 0u && !(v > 0.0)) v = 0.0;
  x[pc.base2 + plane * hw + k] = v;
}
