#version 450
#extension GL_GOOGLE_include_directive : require
// fgp_st_dual: (p, q, r) = P((p, q, r)_in + (step, step, step_t) L^T(x)), the dual half of a
// space-time FGP iteration, L^T(x) = (x - x[i+1], x - x[j+1], mu_t (x - x[f+1])), projected
// as `projection` says (FgpStDualParams in src/ops/op_params.hpp). Mirrors cpu_ref::fgp_st_dual
// (src/cpu_ref/fgp_st.cpp).
// Parity: exact if sqrt and division are correctly rounded on the device (they are on
// lavapipe: the kernel check would show otherwise).
// Bindings: 0 dual_in (read), 1 x (read), 2 dual_out (write; may alias dual_in: each pixel reads
// only its own dual values). Grid: x < w, y < h, z = plane (frame-major); local size 64 x 4.
#include "common/stinr.glsl"
layout(local_size_x = 64, local_size_y = 4) in;
layout(std430, binding = 0) readonly buffer R { float din[]; };
layout(std430, binding = 1) readonly buffer X { float x[]; };
layout(std430, binding = 2) writeonly buffer P { float dout[]; };
layout(push_constant) uniform PC {
  STINR_HEADER uint frames; uint channels; uint h; uint w; uint projection; float step; float step_t; float mu_t;
} pc;

void main() {
  const uint j = gl_GlobalInvocationID.x, i = gl_GlobalInvocationID.y, plane = gl_GlobalInvocationID.z;
  if (j >= pc.w || i >= pc.h) return;
  const uint hw = pc.h * pc.w, k = i * pc.w + j, f = plane / pc.channels;
  const bool next = f + 1u < pc.frames;
  const uint X0 = pc.base1 + plane * hw, R0 = pc.base0 + 3u * plane * hw, P0 = pc.base2 + 3u * plane * hw;
  precise const float gx = i + 1u < pc.h ? x[X0 + k] - x[X0 + k + pc.w] : 0.0;
  precise const float gy = j + 1u < pc.w ? x[X0 + k] - x[X0 + k + 1u] : 0.0;
  precise const float gt = next ? x[X0 + k] - x[X0 + pc.channels * hw + k] : 0.0;
  precise const float a = i + 1u < pc.h ? din[R0 + k] + pc.step * gx : 0.0;
  precise const float c = j + 1u < pc.w ? din[R0 + hw + k] + pc.step * gy : 0.0;
  precise const float e = next ? din[R0 + 2u * hw + k] + pc.step_t * (pc.mu_t * gt) : 0.0;
  precise float pa = a, pc2 = c, pe = e;
  if (pc.projection == 1u) {
    precise const float n = sqrt(a * a + c * c + e * e);
    const float d = n > 1.0 ? n : 1.0;
    pa = a / d;
    pc2 = c / d;
    pe = e / d;
  } else if (pc.projection == 2u) {
    precise const float n = sqrt(a * a + c * c);
    const float d = n > 1.0 ? n : 1.0;
    pa = a / d;
    pc2 = c / d;
    pe = e > 1.0 ? 1.0 : (e < -1.0 ? -1.0 : e);
  }
  dout[P0 + k] = pa;
  dout[P0 + hw + k] = pc2;
  dout[P0 + 2u * hw + k] = pe;
}
