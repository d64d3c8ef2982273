#version 450
#extension GL_GOOGLE_include_directive : require
// fma_peak: the FMA microkernel of `stinr bench kernels` (FmaPeakParams in src/ops/op_params.hpp):
// kFmaChains = 8 independent chains acc_k = fma(acc_k, a, b) per element, iters times, from
// acc_k = x[i] + k; y[i] = the chains' sum in ascending k (precise: no reassociation). Mirrors
// cpu_ref::fma_peak (src/cpu_ref/fma_peak.cpp). Parity: bounded, 1e-5: the CPU's fma is one
// rounding, but Vulkan lets fma round its product on its own, and lavapipe does.
// Bindings: 0 x (read), 1 y (write). One invocation per element. local_size 256.
#include "common/stinr.glsl"
layout(local_size_x = 256) in;
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) writeonly buffer Y { float y[]; };
layout(push_constant) uniform PC { STINR_HEADER uint n; uint iters; float a; float b; } pc;

void main() {
  const uint i = stinr_index();
  if (i >= pc.total) return;
  precise float acc[8];
  for (uint k = 0u; k < 8u; ++k) acc[k] = x[pc.base0 + i] + float(k);
  for (uint t = 0u; t < pc.iters; ++t)
    for (uint k = 0u; k < 8u; ++k) acc[k] = fma(acc[k], pc.a, pc.b);
  precise float s = acc[0];
  for (uint k = 1u; k < 8u; ++k) s = s + acc[k];
  y[pc.base1 + i] = s;
}
