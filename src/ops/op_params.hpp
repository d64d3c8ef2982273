#pragma once
// Parameters of each op, shared by cpu_ref and the Vulkan host code. The layouts of the
// *Params structs that shaders read as push constants are mirrored in shaders/common/*.glsl:
// keep both in step (static_asserts below pin the sizes).
#include <algorithm>
#include <cstddef>
#include <cstdint>

// The parameters of three op families, each in its own file: ADMM's, the encodings' (sinusoidal
// and hash grid) and the untrained network's layers.
#include "ops/admm_params.hpp"
#include "ops/encoding_params.hpp"
#include "ops/udn_params.hpp"

namespace stinr {

// Packed layout of a batched real 2-D FFT of nx x ny (x fastest), in place: each real row
// holds nx values followed by padding to row_stride() = 2 * (nx / 2 + 1) floats, so the same
// storage holds the half spectrum of ny rows of (nx / 2 + 1) complex values (re, im).
//
// The data window (data_h x data_w at the top left of each plane; 0 = the whole plane): the
// input of a forward transform is zero outside it, which the caller guarantees, and after an
// inverse only the window is valid. Backends use it to skip work on the zero padding (VkFFT's
// performZeropadding, row skipping on the CPU).
struct FftShape {
  int nx = 0, ny = 0, batches = 0;
  int data_h = 0, data_w = 0;
  int window_h() const { return data_h > 0 && data_h < ny ? data_h : ny; }
  int window_w() const { return data_w > 0 && data_w < nx ? data_w : nx; }
  int half() const { return nx / 2 + 1; }
  int row_stride() const { return 2 * half(); }
  size_t plane_floats() const { return size_t(row_stride()) * size_t(ny); }
  size_t floats() const { return plane_floats() * size_t(batches); }
  bool operator==(const FftShape&) const = default;
};

// pad: dst[p][y][x] = src[p][y][x] for y < src_h, x < src_w; 0 elsewhere, for every
// y < dst_h, x < dst_stride (the R2C padding columns too). Planes p < planes.
struct PadParams {
  uint32_t planes, src_h, src_w, dst_h, dst_stride;
};

// crop: dst[p][y][x] = src[p][y][x] for y < h, x < w; dst is dense (h x w per plane), src
// has src_h rows of src_stride floats per plane. The adjoint of pad, and pad's left inverse.
struct CropParams {
  uint32_t planes, h, w, src_h, src_stride;
};

// cmul: in place, spec[p][k] = spec[p][k] * K[p % kernel_planes][k] (conjugate of K when
// conjugate != 0), complex interleaved; each plane holds `rows` rows of `row` complex values.
// The adjoint of a convolution is the same product with conj(K).
struct CmulParams {
  uint32_t planes, kernel_planes, row, rows, conjugate;
  uint64_t plane_complex() const { return uint64_t(row) * rows; }
};

// axpby: y[i] = a * x[i] + b * y[i], i < n.
struct AxpbyParams {
  uint32_t n;
  float a, b;
};

// vmul: y[i] = w[i] * y[i], i < n.
struct VmulParams {
  uint32_t n;
};

// fma_peak: the FMA microkernel the benchmarks measure a device's peak with (stinr bench
// kernels): element i runs kFmaChains independent chains acc_k = fma(acc_k, a, b), iters times,
// from acc_k = x[i] + k, then y[i] = sum of the chains in ascending k. 2 * kFmaChains * iters
// flops per element; a close to 1 and b small keep every value normal.
constexpr uint32_t kFmaChains = 8;
struct FmaPeakParams {
  uint32_t n, iters;
  float a = 0.9999f, b = 1e-4f;
};

// The two halves of one FGP iteration (Beck & Teboulle 2009) for the prox of isotropic TV
// with forward differences, on planes of h x w. Dual variables are stored per plane as a p
// plane then a q plane (2 h w floats); p is zero on the last row and q on the last column.
//   L(p, q)[i][j] = p[i][j] + q[i][j] - p[i-1][j] - q[i][j-1]        (terms outside are 0)
//   L^T(x)        = (x[i][j] - x[i+1][j], x[i][j] - x[i][j+1])       (0 on the last row / column)
// fgp_primal: x = P_C(b - lambda L(p, q)), P_C = max(., 0) when nonneg != 0, else identity.
struct FgpPrimalParams {
  uint32_t planes, h, w, nonneg;
  float lambda;
};
// fgp_dual: (p, q) = P_P((r, s) + step L^T(x)), P_P scaling each (p, q)[i][j] by
// 1 / max(1, sqrt(p^2 + q^2)); step = 1 / (8 lambda). In place (out may be the input): each
// pixel reads only its own dual values.
struct FgpDualParams {
  uint32_t planes, h, w;
  float step;
};

// The space-time FGP (the prox of space-time TV, recon/tv_prox.hpp): the same two halves over a
// window of `frames` frames of `channels` planes each (planes in frame-major order, as a Video
// holds them), with a third dual component r along time, weighted by mu_t. Dual variables per
// image plane: a p plane, a q plane, an r plane (3 h w floats); r is zero on the last frame.
//   L(p, q, r)[f] = L(p, q)[f] + mu_t (r[f] - r[f-1])                  (r[-1] = 0)
//   L^T(x)[f]     = (L^T(x)[f] as above, mu_t (x[f] - x[f+1]))         (0 on the last frame)
// so TV(x) = sum over pixels and frames of |L^T(x)| (isotropic) or |(p, q) part| + |r part|
// (anisotropic in time), and mu_t = 0 gives the 2-D FGP's values.
// fgp_st_primal: x = P_C(b - lambda L(p, q, r)).
struct FgpStPrimalParams {
  uint32_t frames, channels, h, w, nonneg;
  float lambda, mu_t;
  uint32_t planes() const { return frames * channels; }
};
// fgp_st_dual: (p, q, r) = P((p, q, r)_in + (step, step, step_t) L^T(x)), in place as fgp_dual.
// projection: kFgpNoProjection (the linear map itself: the operator checks use it), kFgpIsotropic
// (each (p, q, r) scaled by 1 / max(1, |(p, q, r)|)) or kFgpAnisotropicTime ((p, q) by
// 1 / max(1, |(p, q)|), r clamped to [-1, 1]). Isotropic takes one step for all three.
constexpr uint32_t kFgpNoProjection = 0, kFgpIsotropic = 1, kFgpAnisotropicTime = 2;
struct FgpStDualParams {
  uint32_t frames, channels, h, w, projection;
  float step, step_t, mu_t;
  uint32_t planes() const { return frames * channels; }
};

// Half-precision storage (--precision fp16). A tensor of n halves takes (n + 1) / 2 float slots
// of a buffer, two halves a 32-bit word: element e in the low 16 bits of word e / 2 when e is
// even, the high 16 bits when odd (GLSL's packHalf2x16 / unpackHalf2x16). A view's offset stays
// in float slots, so a half tensor starts at an even element. Widening is exact; narrowing
// saturates at +-65504 (kHalfMax: a finite value never becomes inf), then rounds to nearest
// even and keeps subnormal halves; NaN stays NaN. Both faces convert in integer arithmetic
// (src/cpu_ref/half.hpp, shaders/common/half.glsl): the same bits on every device.
constexpr float kHalfMax = 65504.f;
constexpr size_t half_slots(size_t n) { return (n + 1) / 2; }
// Float slots of a tensor of n elements, halves when `half`.
constexpr size_t slots(size_t n, bool half) { return half ? half_slots(n) : n; }
// Elements that n rows of `width` spaced `stride` apart cover (the last row unpadded).
constexpr size_t volume(uint64_t a, uint64_t b, uint64_t c) { return size_t(a * b * c); }
constexpr size_t row_span(uint32_t n, uint32_t stride, uint32_t width) { return n ? size_t(n - 1) * stride + width : 0; }
// pack_half: out word k = (half(in[2k]), half(in[2k + 1])), the high half 0 past n.
struct PackHalfParams {
  uint32_t n;
  size_t words() const { return half_slots(n); }
};
// Which of an MLP op's tensors are half-precision (MlpParams::half, MlpGradParams::half): the
// layer's input activations (mlp_forward's in, mlp_backward_data's ReLU mask `in`,
// mlp_backward_weights' in), its weights (W and b), its output (mlp_forward's out). Gradients
// (dout, din, dW) stay fp32 and every sum accumulates in fp32.
constexpr uint32_t kHalfIn = 1, kHalfWeights = 2, kHalfOut = 4;

// One dense layer of an MLP over n points, point-major activations (row n of a matrix of
// in_stride / out_stride floats). Parameters: W (out_dim x in_dim, row-major) then b (out_dim),
// contiguous. Every sum runs in ascending index order, each product and sum rounded on its own.
// mlp_forward: out[n][j] = act(b[j] + sum_i W[j][i] in[n][i]), act = ReLU when relu != 0.
struct MlpParams {
  uint32_t n, in_dim, out_dim, in_stride, out_stride, relu;
  uint32_t half = 0;  // kHalfIn | kHalfWeights | kHalfOut (below): those tensors stored as halves
  size_t weights() const { return size_t(out_dim) * (in_dim + 1); }
  size_t in_rows() const { return row_span(n, in_stride, in_dim); }
  size_t out_rows() const { return row_span(n, out_stride, out_dim); }
  size_t in_slots() const { return slots(in_rows(), half & kHalfIn); }
  size_t out_slots() const { return slots(out_rows(), half & kHalfOut); }
  size_t weight_slots() const { return slots(weights(), half & kHalfWeights); }
};
// mlp_backward_data: din[n][i] = sum_j W[j][i] dout[n][j], then 0 where relu != 0 and the
// layer's input activation a[n][i] <= 0 (the ReLU of the layer below). Same MlpParams.
// mlp_backward_weights: dW[j][i] = sum_n dout[n][j] in[n][i], db[j] = sum_n dout[n][j], summed
// in chunks of kMlpGradChunk consecutive points (the last may be shorter): each chunk's partial
// sum runs over its points in ascending order from zero, and the partials are added to the
// gradient in ascending chunk order, g = ((g + p_0) + p_1) + ..., starting from the gradient
// buffer's old value when accumulate != 0, else from p_0. The chunk size is fixed, not the
// device's: a GPU sums the chunks in parallel (pass 1) and adds the partials in order (pass 2,
// sum_partials), a CPU thread folds each chunk as it goes, and both give the same bits; and
// 256-term partials round less than one serial sum over a frame's points.
constexpr uint32_t kMlpGradChunk = 256;
struct MlpGradParams {
  uint32_t n, in_dim, out_dim, in_stride, out_stride, accumulate;
  uint32_t half = 0;  // kHalfIn: `in` stored as halves
  size_t in_slots() const { return slots(row_span(n, in_stride, in_dim), half & kHalfIn); }
  size_t out_rows() const { return row_span(n, out_stride, out_dim); }
  size_t weights() const { return size_t(out_dim) * (in_dim + 1); }
  uint32_t chunks() const { return (n + kMlpGradChunk - 1) / kMlpGradChunk; }
};
// sum_partials: out[i] = fold of `parts` partial sums stored part after part (parts[k n + i]),
// k ascending: out = ((out + p_0) + p_1) + ... when accumulate != 0, else (p_0 + p_1) + ...
// The second pass of the chunked weight gradients on the Vulkan backend.
struct SumPartialsParams {
  uint32_t n, parts, accumulate;
};
// A whole MLP in one op (mlp_fused_forward, mlp_fused_backward): in_dim -> depth hidden ReLU
// layers of width -> out_dim, linear last layer, over n points. Weights: each layer's W then b,
// layer after layer, contiguous (the layout of MlpParams repeated). acts and deltas: one
// region per layer, region l (< depth) at l * n * width with rows of width, the last at
// depth * n * width with rows of out_dim; inputs (n x in_dim) and din are contiguous rows.
// mlp_fused_forward writes every layer's output into acts (what the backward pass needs),
// each element the same sum as mlp_forward's. mlp_fused_backward takes dL/d(last output) in
// deltas' last region and writes, top down, every other region (dL/d of that layer's output,
// masked by its ReLU) and din = dL/d(input): each element the same sum as
// mlp_backward_data's. Widths up to kMlpFusedMaxWidth (a workgroup's tile lives in shared
// memory); wider networks use the per-layer ops.
constexpr uint32_t kMlpFusedMaxWidth = 256;
struct MlpFusedParams {
  uint32_t n, in_dim, width, depth, out_dim;
  // != 0: weights and the hidden layers' outputs (acts regions l < depth) stored as halves, each
  // region n * width halves (width even); the input, the last region and the deltas stay fp32.
  uint32_t half = 0;
  uint32_t layer_in(uint32_t l) const { return l == 0 ? in_dim : width; }
  uint32_t layer_out(uint32_t l) const { return l == depth ? out_dim : width; }
  size_t layer_weights(uint32_t l) const { return size_t(layer_out(l)) * (layer_in(l) + 1); }
  size_t weight_offset(uint32_t l) const {
    size_t o = 0;
    for (uint32_t k = 0; k < l; ++k) o += layer_weights(k);
    return o;
  }
  size_t weights() const { return weight_offset(depth + 1); }
  // acts' region l, in float slots (a half region holds n * width halves).
  size_t act_offset(uint32_t l) const { return size_t(l) * (half ? half_slots(size_t(n) * width) : size_t(n) * width); }
  size_t acts() const { return act_offset(depth) + size_t(n) * out_dim; }
  // deltas' region l (always fp32).
  size_t delta_offset(uint32_t l) const { return size_t(l) * n * width; }
  size_t deltas() const { return delta_offset(depth) + size_t(n) * out_dim; }
  // The weights' float slots (halves when half).
  size_t weight_slots() const { return half ? half_slots(weights()) : weights(); }
  // Layer l as a per-layer op: fp16 inputs above the first layer, fp16 weights, fp16 outputs
  // below the last.
  MlpParams layer(uint32_t l) const {
    const uint32_t i = layer_in(l), o = layer_out(l);
    const uint32_t h = half ? kHalfWeights | (l > 0 ? kHalfIn : 0u) | (l < depth ? kHalfOut : 0u) : 0u;
    return {n, i, o, i, o, l < depth ? 1u : 0u, h};
  }
  bool fits() const {
    return depth >= 1 && in_dim >= 1 && out_dim >= 1 && width >= 1 && in_dim <= kMlpFusedMaxWidth &&
           width <= kMlpFusedMaxWidth && out_dim <= kMlpFusedMaxWidth && (!half || width % 2 == 0);
  }
};
// mlp_fused_backward_weights: every layer's weight gradient of a fused MLP in one op, for
// `frames` frames of n points each (the fused layout over frames x n points): layer l's input
// is `in` (l = 0) or acts' region l - 1, its output gradient deltas' region l. Each frame's sum is
// mlp_backward_weights' over that frame's n points (its chunks of kMlpGradChunk points start at
// the frame's first point), in frame order, into grad (every layer's W then b, as the weights):
// the first frame's written (or added when accumulate != 0), the others added: the bits of one
// mlp_backward_weights per layer and frame.
struct MlpFusedGradParams {
  MlpFusedParams net;  // net.n: points of all frames (frames x n)
  uint32_t frames, accumulate;
  uint32_t frame_points() const { return frames ? net.n / frames : 0; }
  uint32_t frame_chunks() const { return (frame_points() + kMlpGradChunk - 1) / kMlpGradChunk; }
};

// The INR's output activation, which maps the Object MLP's z (n points x channels,
// point-major) to planar images (channels x n): img[c][k] = scale * s(z[k][c]), with s by kind:
//   0 sigmoid-shaped: s(z) = 1/2 + 1/2 z / sqrt(1 + z^2), onto (0, 1);
//   1 ReLU:           s(z) = max(z, 0);
//   2 squareplus:     s(z) = 1/2 (z + sqrt(1 + z^2)), a smooth ReLU onto (0, inf).
// All are built from sqrt and division only, so they are exact on every backend (exp is not
// correctly rounded on GPUs). inr_output_backward: dz[k][c] = dimg[c][k] * scale * s'(z):
// 1/2 / ((1 + z^2) sqrt(1 + z^2)), (z > 0 ? 1 : 0), 1/2 (1 + z / sqrt(1 + z^2)).
// The kinds, as the shaders take them.
enum InrOutputKind : uint32_t { kOutputSigmoid = 0, kOutputRelu = 1, kOutputSquareplus = 2 };
struct InrOutputParams {
  uint32_t n, channels;
  float scale;
  uint32_t kind;  // InrOutputKind
};
// tv_grad: the gradient of a smoothed isotropic total variation, accumulated:
//   g[e] += weight * dTV/dx[e],  TV = sum over planes and pixels of sqrt(dx^2 + dy^2 + eps2),
// with forward differences dx = x[i][j+1] - x[i][j], dy = x[i+1][j] - x[i][j] (0 on the last
// column and row: Neumann borders), planes of width x height, row-major, one after another. At
// pixel (i, j), with q = dx^2 + dy^2 + eps2 and n = sqrt(q) of each pixel's own differences:
//   dTV/dx[i][j] = -(dx + dy) / n (i, j) + dx / n (i, j - 1) [j > 0] + dy / n (i - 1, j) [i > 0],
// summed in that order. The INR's object prior (src/inr): FISTA-TV's regulariser on the rendered
// frames. Exact on lavapipe and the CPU (division and sqrt are correctly rounded there).
struct TvGradParams {
  uint32_t width, height, planes;
  float weight, eps2;
};
// motion_tv_grad: the gradient of a smoothed total variation in time of the warped points,
// accumulated: x is `frames` blocks of `points` 2-vectors (x, y), one after another, and
//   g[f][i] += weight * dTVt/dx[f][i],  TVt = sum over f < frames - 1 and i of n_f(i),
//   n_f(i) = sqrt(|x[f + 1][i] - x[f][i]|^2 + eps2) = sqrt((ax^2 + ay^2) + eps2),
// so, per component, dTVt/dx[f][i] = a_{f-1} / n_{f-1} [f > 0] - a_f / n_f [f < frames - 1],
// summed in that order from 0 (a_f = x[f + 1][i] - x[f][i]). The INR's motion-TV prior
// (src/inr): the frames of a step, in their order, whose still parts then do not move between
// frames (L1-like: a moving part pays its speed, not its square). Exact on lavapipe and the
// CPU (division and sqrt are correctly rounded there).
struct MotionTvGradParams {
  uint32_t points, frames;
  float weight, eps2;
};
// adam: for i < n, with g the gradient:
//   m = b1 m + (1 - b1) g;  v = b2 v + (1 - b2) g g;  p = p - lr (m c1) / (sqrt(v c2) + eps),
// c1 = 1 / (1 - b1^t), c2 = 1 / (1 - b2^t) (bias corrections, computed on the host).
struct AdamParams {
  uint32_t n;
  float lr, b1, b2, eps, c1, c2;
};


static_assert(sizeof(TvGradParams) == 20 && sizeof(MotionTvGradParams) == 16, "pushed as is");
static_assert(sizeof(FmaPeakParams) == 16, "FmaPeakParams is pushed as is");
static_assert(sizeof(MlpFusedGradParams) == 32 && sizeof(SumPartialsParams) == 12, "push-constant layouts are mirrored in shaders/");
static_assert(sizeof(MlpParams) == 28 && sizeof(MlpGradParams) == 28 && sizeof(MlpFusedParams) == 24 && sizeof(PackHalfParams) == 4 && sizeof(InrOutputParams) == 16 &&
              sizeof(AdamParams) == 28, "push-constant layouts are mirrored in shaders/");

static_assert(sizeof(PadParams) == 20 && sizeof(CropParams) == 20 && sizeof(CmulParams) == 20 &&
              sizeof(AxpbyParams) == 12 && sizeof(FgpPrimalParams) == 20 && sizeof(FgpDualParams) == 16 &&
              sizeof(FgpStPrimalParams) == 28 && sizeof(FgpStDualParams) == 32,
              "push-constant layouts are mirrored in shaders/");


// The grid an op is dispatched on, in invocations (host/vk_backend.cpp): ny == 0 for a 1-D op
// of nx invocations of a local size kLocalSize shader; else nx x ny x nz invocations of a
// (kLocal2dX, kLocal2dY, 1) one. variant: the pipeline's specialisation constant 0 (fp16).
// The local sizes are the shaders' (shaders/common/*.glsl), mirrored here.
constexpr uint32_t kLocalSize = 256;
constexpr uint32_t kLocal2dX = 64, kLocal2dY = 4;
struct Grid {
  uint64_t nx = 0;
  uint32_t ny = 0, nz = 1, variant = 0;
};
// Tiles of 64 along n, as the tiled MLP shaders cover them.
constexpr uint64_t tiles64(uint64_t n) { return (n + 63) / 64; }

// Every kernel op, once, a row each: its name (shaders/<name>.comp, cpu_ref::<name>), its
// parameters, its buffers (In: read; Out: written, or read and written), the same names as
// passed on, its grid, the float slots each buffer's view must hold (in the buffers' order),
// and the shape rule its parameters must meet beyond that (backend/backend_checks.cpp; `any`:
// none). From this list come the backends' public ops and their view checks (backend/
// backend.hpp, backend_checks.cpp), the CPU reference's declarations (cpu_ref/ops.hpp), the CPU
// backend's do_<op> (a call of cpu_ref::<op>) and the Vulkan backend's (one dispatch on that
// grid). The ops whose weight gradients are summed over chunks in two passes
// (STINR_CHUNKED_OPS) have hand-written Vulkan bodies instead, and no grid.
// docs/kernels.md, "Adding an op".
// clang-format off
#define STINR_GRID_OPS(X) \
  X(pad, PadParams, (In src, Out dst), (src, dst), (p.dst_stride, p.dst_h, p.planes), \
    (volume(p.planes, p.src_h, p.src_w), volume(p.planes, p.dst_h, p.dst_stride)), any) \
  X(crop, CropParams, (In src, Out dst), (src, dst), (p.w, p.h, p.planes), \
    (volume(p.planes, p.src_h, p.src_stride), volume(p.planes, p.h, p.w)), any) \
  X(cmul, CmulParams, (Out spec, In kernel), (spec, kernel), (p.row, p.rows, p.planes), \
    (2 * p.planes * p.plane_complex(), 2 * p.kernel_planes * p.plane_complex()), any) \
  X(axpby, AxpbyParams, (In x, Out y), (x, y), (p.n), (p.n, p.n), any) \
  X(vmul, VmulParams, (In w, Out y), (w, y), (p.n), (p.n, p.n), any) \
  X(fma_peak, FmaPeakParams, (In x, Out y), (x, y), (p.n), (p.n, p.n), any) \
  X(fgp_primal, FgpPrimalParams, (In b, In dual, Out x), (b, dual, x), (p.w, p.h, p.planes), \
    (volume(p.planes, p.h, p.w), 2 * volume(p.planes, p.h, p.w), volume(p.planes, p.h, p.w)), any) \
  X(fgp_dual, FgpDualParams, (In dual_in, In x, Out dual_out), (dual_in, x, dual_out), (p.w, p.h, p.planes), \
    (2 * volume(p.planes, p.h, p.w), volume(p.planes, p.h, p.w), 2 * volume(p.planes, p.h, p.w)), any) \
  X(fgp_st_primal, FgpStPrimalParams, (In b, In dual, Out x), (b, dual, x), (p.w, p.h, p.planes()), \
    (volume(p.planes(), p.h, p.w), 3 * volume(p.planes(), p.h, p.w), volume(p.planes(), p.h, p.w)), any) \
  X(fgp_st_dual, FgpStDualParams, (In dual_in, In x, Out dual_out), (dual_in, x, dual_out), (p.w, p.h, p.planes()), \
    (3 * volume(p.planes(), p.h, p.w), volume(p.planes(), p.h, p.w), 3 * volume(p.planes(), p.h, p.w)), fgp_st_shape) \
  X(mlp_forward, MlpParams, (In in, In weights, Out out), (in, weights, out), \
    (tiles64(p.out_dim) * kLocal2dX, uint32_t(tiles64(p.n) * kLocal2dY), 1, p.half), \
    (p.in_slots(), p.weight_slots(), p.out_slots()), half_out_rows) \
  X(mlp_backward_data, MlpParams, (In dout, In weights, In in, Out din), (dout, weights, in, din), \
    (tiles64(p.in_dim) * kLocal2dX, uint32_t(tiles64(p.n) * kLocal2dY), 1, p.half), \
    (p.out_rows(), p.weight_slots(), p.in_slots(), p.in_rows()), fp32_out) \
  X(mlp_fused_forward, MlpFusedParams, (In in, In weights, Out acts), (in, weights, acts), (p.n, 0, 1, p.half), \
    (size_t(p.n) * p.in_dim, p.weight_slots(), p.acts()), fused_fits) \
  X(mlp_fused_backward, MlpFusedParams, (In weights, In acts, Out deltas, Out din), (weights, acts, deltas, din), \
    (p.n, 0, 1, p.half), (p.weight_slots(), p.acts(), p.deltas(), size_t(p.n) * p.in_dim), fused_fits) \
  X(sum_partials, SumPartialsParams, (In parts, Out out), (parts, out), (p.n), (size_t(p.n) * p.parts, p.n), \
    some_parts) \
  X(pack_half, PackHalfParams, (In in, Out out), (in, out), (p.words()), (p.n, p.words()), any) \
  X(conv2d, Conv2dParams, (In in, In weights, Out out), (in, weights, out), (p.out_size()), \
    (p.in_size(), p.weights(), p.out_size()), conv_shape) \
  X(conv2d_backward_data, Conv2dParams, (In dout, In weights, Out din), (dout, weights, din), (p.in_size()), \
    (p.out_size(), p.weights(), p.in_size()), conv_shape) \
  X(leaky_relu, LeakyReluParams, (In x, Out y), (x, y), (p.n), (p.n, p.n), any) \
  X(leaky_relu_backward, LeakyReluParams, (In x, In dy, Out dx), (x, dy, dx), (p.n), (p.n, p.n, p.n), any) \
  X(batch_norm, BatchNormParams, (In x, In affine, Out y, Out stats), (x, affine, y, stats), \
    (uint64_t(p.channels) * kLocalSize), (p.size(), 2 * size_t(p.channels), p.size(), 3 * size_t(p.channels)), \
    norm_shape) \
  X(batch_norm_backward, BatchNormParams, (In x, In stats, Out grad, Out dy), (x, stats, grad, dy), \
    (uint64_t(p.channels) * kLocalSize), (p.size(), 3 * size_t(p.channels), 2 * size_t(p.channels), p.size()), \
    norm_backward_shape) \
  X(upsample2x, UpsampleParams, (In in, Out out), (in, out), (p.out_size()), (p.in_size(), p.out_size()), \
    upsample_shape) \
  X(upsample2x_backward, UpsampleParams, (In dout, Out din), (dout, din), (p.in_size()), \
    (p.out_size(), p.in_size()), upsample_shape) \
  X(inr_output, InrOutputParams, (In z, Out img), (z, img), (uint64_t(p.n) * p.channels), \
    (size_t(p.n) * p.channels, size_t(p.n) * p.channels), any) \
  X(inr_output_backward, InrOutputParams, (In z, In dimg, Out dz), (z, dimg, dz), (uint64_t(p.n) * p.channels), \
    (size_t(p.n) * p.channels, size_t(p.n) * p.channels, size_t(p.n) * p.channels), any) \
  X(tv_grad, TvGradParams, (In x, Out g), (x, g), (uint64_t(p.width) * p.height * p.planes), \
    (volume(p.width, p.height, p.planes), volume(p.width, p.height, p.planes)), tv_shape) \
  X(motion_tv_grad, MotionTvGradParams, (In x, Out g), (x, g), (uint64_t(p.points) * p.frames), \
    (volume(p.points, p.frames, 2), volume(p.points, p.frames, 2)), motion_tv_shape) \
  X(adam, AdamParams, (In grad, Out param, Out m, Out v), (grad, param, m, v), (p.n), (p.n, p.n, p.n, p.n), any) \
  X(encode, EncodeParams, (In in, Out out), (in, out), (uint64_t(p.n) * p.dims), (size_t(p.n) * p.dims, p.span()), \
    any) \
  X(encode_backward, EncodeParams, (In in, In grad_out, Out grad_in), (in, grad_out, grad_in), \
    (uint64_t(p.n) * p.dims), (size_t(p.n) * p.dims, p.span(), size_t(p.n) * p.dims), any) \
  X(hash_encode, HashEncodeParams, (In in, In table, Out out), (in, table, out), (uint64_t(p.n) * p.levels), \
    (size_t(p.n) * p.dims, p.params(), p.span()), hash_shape) \
  X(hash_encode_backward, HashEncodeParams, (In in, In grad_out, Out accum), (in, grad_out, accum), \
    (uint64_t(p.n) * p.levels), (size_t(p.n) * p.dims, p.span(), 2 * p.params()), hash_shape) \
  X(hash_encode_backward_input, HashEncodeParams, (In in, In table, In grad_out, Out grad_in), \
    (in, table, grad_out, grad_in), (p.n), (size_t(p.n) * p.dims, p.params(), p.span(), size_t(p.n) * p.dims), \
    hash_shape) \
  X(hash_grad_finalize, HashGradParams, (Out accum, Out grad), (accum, grad), (p.n), (2 * size_t(p.n), p.n), any) \
  X(admm_tv, AdmmTvParams, (In x, Out u, Out eta), (x, u, eta), (p.nx, p.ny, p.planes), \
    (volume(p.planes, p.ny, p.stride), 2 * volume(p.planes, p.ny, p.nx), 2 * volume(p.planes, p.ny, p.nx)), any) \
  X(admm_v, AdmmVParams, (Out mx, In y, Out xi, Out v), (mx, y, xi, v), (p.stride, p.ny, p.planes), \
    (volume(p.planes, p.ny, p.stride), volume(p.planes, p.h, p.w), volume(p.planes, p.ny, p.nx), \
     volume(p.planes, p.ny, p.nx)), any) \
  X(admm_r, AdmmRParams, (Out x, In u, In eta, Out wr), (x, u, eta, wr), (p.stride, p.ny, p.planes), \
    (volume(p.planes, p.ny, p.stride), 2 * volume(p.planes, p.ny, p.nx), 2 * volume(p.planes, p.ny, p.nx), \
     2 * volume(p.planes, p.ny, p.nx)), any) \
  X(admm_xspec, AdmmXspecParams, (Out a, Out b, In h, In rdiv), (a, b, h, rdiv), (p.row, p.rows, p.planes), \
    (2 * p.planes * p.plane_complex(), 2 * p.planes * p.plane_complex(), 2 * p.kernel_planes * p.plane_complex(), \
     p.kernel_planes * p.plane_complex()), any)
#define STINR_CHUNKED_OPS(X) \
  X(mlp_backward_weights, MlpGradParams, (In dout, In in, Out grad), (dout, in, grad), (), \
    (p.out_rows(), p.in_slots(), p.weights()), half_in_only) \
  X(mlp_fused_backward_weights, MlpFusedGradParams, (In deltas, In acts, In in, Out grad), (deltas, acts, in, grad), (), \
    (p.net.deltas(), p.net.act_offset(p.net.depth), size_t(p.net.n) * p.net.in_dim, p.net.weights()), frames_fit) \
  X(conv2d_backward_weights, Conv2dParams, (In dout, In in, Out grad), (dout, in, grad), (), \
    (p.out_size(), p.in_size(), p.weights()), conv_shape)
#define STINR_BACKEND_OPS(X) STINR_GRID_OPS(X) STINR_CHUNKED_OPS(X)
// clang-format on
#define STINR_UNPAREN(...) __VA_ARGS__

}  // namespace stinr
