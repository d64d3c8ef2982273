#pragma once
// The CPU reference: one function per kernel, same name and same per-element order of
// operations as shaders/<op>.comp, so results are bit-identical where the parity is exact.
// This file is also the CPU fallback users run: loops are threaded over planes or rows and
// written so the compiler can vectorise them without reordering arithmetic
// (-ffp-contract=off, never -ffast-math). Nothing here includes Vulkan.
#include <string>

#include "ops/op_params.hpp"

namespace stinr::cpu_ref {

// One function per op of the op list (ops/op_params.hpp): In buffers are read, Out buffers
// written (or read and written).
using In = const float*;
using Out = float*;
#define STINR_CPU_REF_OP(name, P, decl, args, ...) void name(const P& p, STINR_UNPAREN decl);
STINR_BACKEND_OPS(STINR_CPU_REF_OP)
#undef STINR_CPU_REF_OP

// The vector path the MLP kernels run on this CPU, in words ("AVX2, 8 lanes"); BadInput for a
// bad STINR_CPU_VECTOR_LANES.
std::string mlp_vector_path();
int vector_lanes();  // the MLP kernels' lanes per vector: 16, 8 or 4

// Batched in-place 2-D real FFT on the packed layout of FftShape (our Stockham FFT, fft_plan.hpp).
// Parity with VkFFT is bounded, not exact: the two libraries use different radix orders.
void fft2_r2c(const FftShape& s, float* data);
void fft2_c2r(const FftShape& s, float* data);

// Host-side utility, not a backend op: in-place complex 2-D FFT of ny x nx (x fastest) on split
// real/imaginary arrays, unnormalised; sizes 7-smooth. Used by the simulator's optics.
void fft2_complex(int ny, int nx, float* re, float* im, bool inverse);

}  // namespace stinr::cpu_ref
