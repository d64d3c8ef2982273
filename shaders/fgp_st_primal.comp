#version 450
#extension GL_GOOGLE_include_directive : require
// fgp_st_primal: x = P_C(b - lambda (L(p, q) + mu_t (r[f] - r[f-1]))), the primal half of a
// space-time FGP iteration (FgpStPrimalParams in src/ops/op_params.hpp). Mirrors
// cpu_ref::fgp_st_primal (src/cpu_ref/fgp_st.cpp).
// Parity: exact (two products, fixed-order sums, a comparison; precise forbids contraction).
// Bindings: 0 b (read), 1 dual (read: p, q, r planes per image plane), 2 x (write).
// Grid: x < w, y < h, z = plane (frame-major: plane = frame x channels + channel); local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) readonly buffer B { float b[]; };
layout(std430, binding = 1) readonly buffer D { float dual[]; };
layout(std430, binding = 2) writeonly buffer X { float x[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint frames; uint channels; uint h; uint w; uint nonneg; float lambda; float mu_t;
} pc;

void main() {
  const uint j = gl_GlobalInvocationID.x, i = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  if (j >= pc.w || i >= pc.h) return;
  const uint hw = pc.h * pc.w, k = i * pc.w + j, f = plane / pc.channels;
  const uint P = pc.base1 + 3u * plane * hw, Q = P + hw, R = Q + hw;
  precise float ls = (i + 1u < pc.h ? dual[P + k] : 0.0) + (j + 1u < pc.w ? dual[Q + k] : 0.0);
  if (i > 0u) ls = ls - dual[P + k - pc.w];
  if (j > 0u) ls = ls - dual[Q + k - 1u];
  precise float lt = f + 1u < pc.frames ? dual[R + k] : 0.0;
  if (f > 0u) lt = lt - dual[R - 3u * pc.channels * hw + k];
  precise const float l = ls + pc.mu_t * lt;
  precise float v = b[pc.base0 + plane * hw + k] - pc.lambda * l;
  if (pc.nonneg != 0u && !(v > 0.0)) v = 0.0;
  x[pc.base2 + plane * hw + k] = v;
}
