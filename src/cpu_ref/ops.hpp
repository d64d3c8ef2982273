#pragma once
// The CPU reference: one function per kernel, same name and same per-element order of
// operations as shaders/<op>.comp, so results are bit-identical where the parity is exact.
// This file is also the CPU fallback users run: loops are threaded over planes or rows and
// written so the compiler can vectorise them without reordering arithmetic
// (-ffp-contract=off, never -ffast-math). Nothing here includes Vulkan.
#include <string>

#include "ops/op_params.hpp"

namespace stinr::cpu_ref {

void pad(const PadParams& p, const float* src, float* dst);
void crop(const CropParams& p, const float* src, float* dst);
void cmul(const CmulParams& p, float* spec, const float* kernel);
void axpby(const AxpbyParams& p, const float* x, float* y);
void vmul(const VmulParams& p, const float* w, float* y);
void fma_peak(const FmaPeakParams& p, const float* x, float* y);
void fgp_primal(const FgpPrimalParams& p, const float* b, const float* dual, float* x);
void fgp_dual(const FgpDualParams& p, const float* dual_in, const float* x, float* dual_out);
void admm_tv(const AdmmTvParams& p, const float* x, float* u, float* eta);
void admm_v(const AdmmVParams& p, float* mx, const float* y, float* xi, float* v);
void admm_r(const AdmmRParams& p, float* x, const float* u, const float* eta, float* wr);
void mlp_forward(const MlpParams& p, const float* in, const float* weights, float* out);
void mlp_backward_data(const MlpParams& p, const float* dout, const float* weights, const float* in, float* din);
void mlp_fused_forward(const MlpFusedParams& p, const float* in, const float* weights, float* acts);
void mlp_fused_backward(const MlpFusedParams& p, const float* weights, const float* acts, float* deltas, float* din);
void mlp_backward_weights(const MlpGradParams& p, const float* dout, const float* in, float* grad);
void mlp_fused_backward_weights(const MlpFusedGradParams& p, const float* deltas, const float* acts, const float* in, float* grad);
void sum_partials(const SumPartialsParams& p, const float* parts, float* out);
void pack_half(const PackHalfParams& p, const float* in, float* out);
void conv2d(const Conv2dParams& p, const float* in, const float* weights, float* out);
void conv2d_backward_data(const Conv2dParams& p, const float* dout, const float* weights, float* din);
void conv2d_backward_weights(const Conv2dParams& p, const float* dout, const float* in, float* grad);
void leaky_relu(const LeakyReluParams& p, const float* x, float* y);
void leaky_relu_backward(const LeakyReluParams& p, const float* x, const float* dy, float* dx);
void batch_norm(const BatchNormParams& p, const float* x, const float* affine, float* y, float* stats);
void batch_norm_backward(const BatchNormParams& p, const float* x, const float* stats, float* grad, float* dy);
void upsample2x(const UpsampleParams& p, const float* in, float* out);
void upsample2x_backward(const UpsampleParams& p, const float* dout, float* din);
// The vector path the MLP kernels run on this CPU, in words ("AVX2, 8 lanes"); BadInput for a
// bad STINR_CPU_VECTOR_LANES.
std::string mlp_vector_path();
int vector_lanes();  // the MLP kernels' lanes per vector: 16, 8 or 4
void tv_grad(const TvGradParams& p, const float* x, float* g);
void motion_tv_grad(const MotionTvGradParams& p, const float* x, float* g);
void inr_output(const InrOutputParams& p, const float* z, float* img);
void inr_output_backward(const InrOutputParams& p, const float* z, const float* dimg, float* dz);
void adam(const AdamParams& p, const float* grad, float* param, float* m, float* v);
void encode(const EncodeParams& p, const float* in, float* out);
void encode_backward(const EncodeParams& p, const float* in, const float* grad_out, float* grad_in);
void hash_encode(const HashEncodeParams& p, const float* in, const float* table, float* out);
void hash_encode_backward(const HashEncodeParams& p, const float* in, const float* grad_out, float* accum);
void hash_encode_backward_input(const HashEncodeParams& p, const float* in, const float* table, const float* grad_out,
                                float* grad_in);
void hash_grad_finalize(const HashGradParams& p, float* accum, float* grad);
void admm_xspec(const AdmmXspecParams& p, float* a, float* b, const float* h, const float* rdiv);

// Batched in-place 2-D real FFT on the packed layout of FftShape (our Stockham FFT, fft_plan.hpp).
// Parity with VkFFT is bounded, not exact: the two libraries use different radix orders.
void fft2_r2c(const FftShape& s, float* data);
void fft2_c2r(const FftShape& s, float* data);

// Host-side utility, not a backend op: in-place complex 2-D FFT of ny x nx (x fastest) on split
// real/imaginary arrays, unnormalised; sizes 7-smooth. Used by the simulator's optics.
void fft2_complex(int ny, int nx, float* re, float* im, bool inverse);

}  // namespace stinr::cpu_ref
