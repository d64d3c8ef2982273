// The view checks of every backend op: the one place where a view is held against what its
// op reads and writes, so a bad call throws BadInput the same way on every backend (the
// Vulkan backend used to bind whatever it was given and read past the buffer).
#include <string>

#include "backend/backend.hpp"
#include "core/error.hpp"

namespace stinr {
namespace {

size_t rows(uint32_t n, uint32_t stride, uint32_t width) { return n ? size_t(n - 1) * stride + width : 0; }

// The view lies inside its buffer and holds at least n floats.
void need(const View& v, size_t n, const char* what) {
  if (!v.buf) bad_input(std::string(what) + ": no buffer");
  if (v.offset > v.buf->size() || v.count > v.buf->size() - v.offset)
    bad_input(std::string(what) + ": view [" + std::to_string(v.offset) + ", " + std::to_string(v.offset + v.count) +
              ") lies outside its buffer of " + std::to_string(v.buf->size()) + " floats");
  if (v.count < n)
    bad_input(std::string(what) + " view holds " + std::to_string(v.count) + " floats, op needs " + std::to_string(n));
}

// Float slots of a tensor of `elements` values, halves when `half`.
size_t slots(size_t elements, bool half) { return half ? half_slots(elements) : elements; }

// A half output is written two elements a word: its rows start at even elements and hold an
// even number of them, so no word is shared with another row or with the caller's padding.
void half_rows(uint32_t stride, uint32_t width, const char* what) {
  if (stride % 2 != 0 || width % 2 != 0)
    bad_input(std::string(what) + ": fp16 output rows need an even width and stride (got " + std::to_string(width) +
              " and " + std::to_string(stride) + ")");
}

// The fused kernels keep a layer in registers: the same contract on every backend.
void fused_fits(const MlpFusedParams& p, const char* op) {
  if (p.half && p.width % 2 != 0)
    bad_input(std::string(op) + ": fp16 hidden layers need an even width (got " + std::to_string(p.width) + ")");
  if (!p.fits())
    bad_input(std::string(op) + ": needs depth >= 1 and layers 1 to " + std::to_string(kMlpFusedMaxWidth) + " wide");
}

}  // namespace

// The hash grid's shape: what its kernels' index arithmetic (32-bit) holds.
void check_hash_encode_shape(const HashEncodeParams& p) {
  if ((p.dims != 2 && p.dims != 3) || p.levels < 1 || p.levels > 32 || p.features < 1 || p.features > 8 ||
      p.log2_size < 1 || p.log2_size > 24 || p.base < 1 || !(p.growth >= 1 && p.growth <= 16))
    bad_input("hash_encode: needs 2 or 3 dims, 1-32 levels, 1-8 features, a table of 2^1 to 2^24 entries, a base "
              "resolution >= 1 and a growth in [1, 16]");
  if (p.resolution(p.levels - 1) >= (1u << 24) || 2 * p.params() >= (size_t(1) << 32))
    bad_input("hash_encode: the finest level or the table is too large for 32-bit indices");
  if (p.stride != 0 && p.stride < p.width()) bad_input("hash_encode: rows narrower than the encoding");
}

void check_pad(const PadParams& p, const View& src, const View& dst) {
  need(dst, size_t(p.planes) * p.dst_h * p.dst_stride, "pad dst");
  need(src, size_t(p.planes) * p.src_h * p.src_w, "pad src");
}

void check_crop(const CropParams& p, const View& src, const View& dst) {
  need(dst, size_t(p.planes) * p.h * p.w, "crop dst");
  need(src, size_t(p.planes) * p.src_h * p.src_stride, "crop src");
}

void check_cmul(const CmulParams& p, const View& spec, const View& kernel) {
  need(spec, 2ull * p.planes * p.plane_complex(), "cmul spec");
  need(kernel, 2ull * p.kernel_planes * p.plane_complex(), "cmul kernel");
}

void check_axpby(const AxpbyParams& p, const View& x, const View& y) {
  need(x, p.n, "axpby x");
  need(y, p.n, "axpby y");
}

void check_fma_peak(const FmaPeakParams& p, const View& x, const View& y) {
  need(x, p.n, "fma_peak x");
  need(y, p.n, "fma_peak y");
}

void check_vmul(const VmulParams& p, const View& w, const View& y) {
  need(w, p.n, "vmul w");
  need(y, p.n, "vmul y");
}

void check_fgp_primal(const FgpPrimalParams& p, const View& b, const View& dual, const View& x) {
  const size_t n = size_t(p.planes) * p.h * p.w;
  need(b, n, "fgp_primal b");
  need(dual, 2 * n, "fgp_primal dual");
  need(x, n, "fgp_primal x");
}

void check_fgp_dual(const FgpDualParams& p, const View& dual_in, const View& x, const View& dual_out) {
  const size_t n = size_t(p.planes) * p.h * p.w;
  need(dual_in, 2 * n, "fgp_dual dual_in");
  need(x, n, "fgp_dual x");
  need(dual_out, 2 * n, "fgp_dual dual_out");
}

void check_mlp_forward(const MlpParams& p, const View& in, const View& weights, const View& out) {
  if (p.half & kHalfOut) half_rows(p.out_stride, p.out_dim, "mlp_forward");
  need(in, slots(rows(p.n, p.in_stride, p.in_dim), p.half & kHalfIn), "mlp_forward in");
  need(weights, slots(p.weights(), p.half & kHalfWeights), "mlp_forward weights");
  need(out, slots(rows(p.n, p.out_stride, p.out_dim), p.half & kHalfOut), "mlp_forward out");
}

void check_mlp_backward_data(const MlpParams& p, const View& dout, const View& weights, const View& in,
                             const View& din) {
  if (p.half & kHalfOut) bad_input("mlp_backward_data: its output (a gradient) is fp32");
  need(dout, rows(p.n, p.out_stride, p.out_dim), "mlp_backward_data dout");
  need(weights, slots(p.weights(), p.half & kHalfWeights), "mlp_backward_data weights");
  need(in, slots(rows(p.n, p.in_stride, p.in_dim), p.half & kHalfIn), "mlp_backward_data in");
  need(din, rows(p.n, p.in_stride, p.in_dim), "mlp_backward_data din");
}

void check_mlp_fused_forward(const MlpFusedParams& p, const View& in, const View& weights, const View& acts) {
  fused_fits(p, "mlp_fused_forward");
  need(in, size_t(p.n) * p.in_dim, "mlp_fused_forward in");
  need(weights, p.weight_slots(), "mlp_fused_forward weights");
  need(acts, p.acts(), "mlp_fused_forward acts");
}

void check_mlp_fused_backward(const MlpFusedParams& p, const View& weights, const View& acts, const View& deltas,
                              const View& din) {
  fused_fits(p, "mlp_fused_backward");
  need(weights, p.weight_slots(), "mlp_fused_backward weights");
  need(acts, p.acts(), "mlp_fused_backward acts");
  need(deltas, p.deltas(), "mlp_fused_backward deltas");
  need(din, size_t(p.n) * p.in_dim, "mlp_fused_backward din");
}

void check_mlp_backward_weights(const MlpGradParams& p, const View& dout, const View& in, const View& grad) {
  need(dout, rows(p.n, p.out_stride, p.out_dim), "mlp_backward_weights dout");
  if (p.half & ~kHalfIn) bad_input("mlp_backward_weights: only its input activations can be fp16");
  need(in, slots(rows(p.n, p.in_stride, p.in_dim), p.half & kHalfIn), "mlp_backward_weights in");
  need(grad, size_t(p.out_dim) * (p.in_dim + 1), "mlp_backward_weights grad");
}

void check_mlp_fused_backward_weights(const MlpFusedGradParams& p, const View& deltas, const View& acts, const View& in,
                                      const View& grad) {
  fused_fits(p.net, "mlp_fused_backward_weights");
  if (p.frames < 1 || p.net.n % p.frames != 0)
    bad_input("mlp_fused_backward_weights: " + std::to_string(p.net.n) + " points are not " + std::to_string(p.frames) +
              " frames of equal size");
  need(deltas, p.net.deltas(), "mlp_fused_backward_weights deltas");
  need(acts, p.net.act_offset(p.net.depth), "mlp_fused_backward_weights acts");
  need(in, size_t(p.net.n) * p.net.in_dim, "mlp_fused_backward_weights in");
  need(grad, p.net.weights(), "mlp_fused_backward_weights grad");
}

// The convolution's shape: what its reflection padding and index arithmetic hold.
void conv_shape(const Conv2dParams& p, const char* op) {
  if ((p.k != 1 && p.k != 3) || (p.stride != 1 && p.stride != 2) || p.cin < 1 || p.cout < 1 || p.h < 1 || p.w < 1)
    bad_input(std::string(op) + ": needs a 1x1 or 3x3 kernel, stride 1 or 2 and at least one channel and pixel");
  if (p.k == 3 && (p.h < 2 || p.w < 2))
    bad_input(std::string(op) + ": reflection padding needs planes of at least 2x2 (got " + std::to_string(p.h) + "x" +
              std::to_string(p.w) + ")");
  if (p.weights() >= (size_t(1) << 31) || p.in_size() >= (size_t(1) << 31) || size_t(p.cout) * p.h * p.w >= (size_t(1) << 31))
    bad_input(std::string(op) + ": too large for 32-bit indices");
}

void check_conv2d(const Conv2dParams& p, const View& in, const View& weights, const View& out) {
  conv_shape(p, "conv2d");
  need(in, p.in_size(), "conv2d in");
  need(weights, p.weights(), "conv2d weights");
  need(out, p.out_size(), "conv2d out");
}

void check_conv2d_backward_data(const Conv2dParams& p, const View& dout, const View& weights, const View& din) {
  conv_shape(p, "conv2d_backward_data");
  need(dout, p.out_size(), "conv2d_backward_data dout");
  need(weights, p.weights(), "conv2d_backward_data weights");
  need(din, p.in_size(), "conv2d_backward_data din");
}

void check_conv2d_backward_weights(const Conv2dParams& p, const View& dout, const View& in, const View& grad) {
  conv_shape(p, "conv2d_backward_weights");
  need(dout, p.out_size(), "conv2d_backward_weights dout");
  need(in, p.in_size(), "conv2d_backward_weights in");
  need(grad, p.weights(), "conv2d_backward_weights grad");
}

void check_leaky_relu(const LeakyReluParams& p, const View& x, const View& y) {
  need(x, p.n, "leaky_relu x");
  need(y, p.n, "leaky_relu y");
}

void check_leaky_relu_backward(const LeakyReluParams& p, const View& x, const View& dy, const View& dx) {
  need(x, p.n, "leaky_relu_backward x");
  need(dy, p.n, "leaky_relu_backward dy");
  need(dx, p.n, "leaky_relu_backward dx");
}

void check_batch_norm(const BatchNormParams& p, const View& x, const View& affine, const View& y, const View& stats) {
  if (p.n == 0) bad_input("batch_norm: a channel needs at least one value");
  if (p.size() >= (size_t(1) << 31)) bad_input("batch_norm: too large for 32-bit indices");
  if (!(p.eps > 0)) bad_input("batch_norm: eps must be positive");
  need(x, p.size(), "batch_norm x");
  need(affine, 2 * size_t(p.channels), "batch_norm affine");
  need(y, p.size(), "batch_norm y");
  need(stats, 3 * size_t(p.channels), "batch_norm stats");
}

void check_batch_norm_backward(const BatchNormParams& p, const View& x, const View& stats, const View& grad, const View& dy) {
  if (p.n == 0) bad_input("batch_norm_backward: a channel needs at least one value");
  if (p.size() >= (size_t(1) << 31)) bad_input("batch_norm_backward: too large for 32-bit indices");
  need(x, p.size(), "batch_norm_backward x");
  need(stats, 3 * size_t(p.channels), "batch_norm_backward stats");
  need(grad, 2 * size_t(p.channels), "batch_norm_backward grad");
  need(dy, p.size(), "batch_norm_backward dy");
}

void check_upsample2x(const UpsampleParams& p, const View& in, const View& out) {
  if (p.out_size() >= (size_t(1) << 31)) bad_input("upsample2x: too large for 32-bit indices");
  need(in, p.in_size(), "upsample2x in");
  need(out, p.out_size(), "upsample2x out");
}

void check_upsample2x_backward(const UpsampleParams& p, const View& dout, const View& din) {
  if (p.out_size() >= (size_t(1) << 31)) bad_input("upsample2x_backward: too large for 32-bit indices");
  need(dout, p.out_size(), "upsample2x_backward dout");
  need(din, p.in_size(), "upsample2x_backward din");
}

void check_pack_half(const PackHalfParams& p, const View& in, const View& out) {
  need(in, p.n, "pack_half in");
  need(out, p.words(), "pack_half out");
}

void check_tv_grad(const TvGradParams& p, const View& x, const View& g) {
  if (p.width == 0 || p.height == 0 || p.planes == 0) bad_input("tv_grad: empty planes");
  need(x, size_t(p.width) * p.height * p.planes, "tv_grad x");
  need(g, size_t(p.width) * p.height * p.planes, "tv_grad g");
}

void check_motion_tv_grad(const MotionTvGradParams& p, const View& x, const View& g) {
  if (p.points == 0 || p.frames == 0) bad_input("motion_tv_grad: no points");
  need(x, size_t(p.points) * p.frames * 2, "motion_tv_grad x");
  need(g, size_t(p.points) * p.frames * 2, "motion_tv_grad g");
}

void check_inr_output(const InrOutputParams& p, const View& z, const View& img) {
  need(z, size_t(p.n) * p.channels, "inr_output z");
  need(img, size_t(p.n) * p.channels, "inr_output img");
}

void check_inr_output_backward(const InrOutputParams& p, const View& z, const View& dimg, const View& dz) {
  need(z, size_t(p.n) * p.channels, "inr_output_backward z");
  need(dimg, size_t(p.n) * p.channels, "inr_output_backward dimg");
  need(dz, size_t(p.n) * p.channels, "inr_output_backward dz");
}

void check_adam(const AdamParams& p, const View& grad, const View& param, const View& m, const View& v) {
  for (const View* b : {&grad, &param, &m, &v}) need(*b, p.n, "adam buffer");
}

void check_encode(const EncodeParams& p, const View& in, const View& out) {
  need(in, size_t(p.n) * p.dims, "encode in");
  need(out, p.span(), "encode out");
}

void check_hash_encode(const HashEncodeParams& p, const View& in, const View& table, const View& out) {
  check_hash_encode_shape(p);
  need(in, size_t(p.n) * p.dims, "hash_encode in");
  need(table, p.params(), "hash_encode table");
  need(out, p.span(), "hash_encode out");
}

void check_hash_encode_backward(const HashEncodeParams& p, const View& in, const View& grad_out, const View& accum) {
  check_hash_encode_shape(p);
  need(in, size_t(p.n) * p.dims, "hash_encode_backward in");
  need(grad_out, p.span(), "hash_encode_backward grad_out");
  need(accum, 2 * p.params(), "hash_encode_backward accum");
}

void check_hash_encode_backward_input(const HashEncodeParams& p, const View& in, const View& table, const View& grad_out,
                                      const View& grad_in) {
  check_hash_encode_shape(p);
  need(in, size_t(p.n) * p.dims, "hash_encode_backward_input in");
  need(table, p.params(), "hash_encode_backward_input table");
  need(grad_out, p.span(), "hash_encode_backward_input grad_out");
  need(grad_in, size_t(p.n) * p.dims, "hash_encode_backward_input grad_in");
}

void check_sum_partials(const SumPartialsParams& p, const View& parts, const View& out) {
  if (p.parts == 0) bad_input("sum_partials: no partial sums (parts = 0)");
  need(parts, size_t(p.n) * p.parts, "sum_partials parts");
  need(out, p.n, "sum_partials out");
}

void check_hash_grad_finalize(const HashGradParams& p, const View& accum, const View& grad) {
  need(accum, 2 * size_t(p.n), "hash_grad_finalize accum");
  need(grad, p.n, "hash_grad_finalize grad");
}

void check_encode_backward(const EncodeParams& p, const View& in, const View& grad_out, const View& grad_in) {
  need(in, size_t(p.n) * p.dims, "encode_backward in");
  need(grad_out, p.span(), "encode_backward grad_out");
  need(grad_in, size_t(p.n) * p.dims, "encode_backward grad_in");
}

void check_admm_tv(const AdmmTvParams& p, const View& x, const View& u, const View& eta) {
  const size_t n = size_t(p.planes) * p.ny * p.nx;
  need(x, size_t(p.planes) * p.ny * p.stride, "admm_tv x");
  need(u, 2 * n, "admm_tv u");
  need(eta, 2 * n, "admm_tv eta");
}

void check_admm_v(const AdmmVParams& p, const View& mx, const View& y, const View& xi, const View& v) {
  const size_t n = size_t(p.planes) * p.ny * p.nx;
  need(mx, size_t(p.planes) * p.ny * p.stride, "admm_v mx");
  need(y, size_t(p.planes) * p.h * p.w, "admm_v y");
  need(xi, n, "admm_v xi");
  need(v, n, "admm_v v");
}

void check_admm_r(const AdmmRParams& p, const View& x, const View& u, const View& eta, const View& wr) {
  const size_t n = size_t(p.planes) * p.ny * p.nx;
  need(x, size_t(p.planes) * p.ny * p.stride, "admm_r x");
  need(u, 2 * n, "admm_r u");
  need(eta, 2 * n, "admm_r eta");
  need(wr, 2 * n, "admm_r wr");
}

void check_admm_xspec(const AdmmXspecParams& p, const View& a, const View& b, const View& h, const View& rdiv) {
  need(a, 2 * p.planes * p.plane_complex(), "admm_xspec a");
  need(b, 2 * p.planes * p.plane_complex(), "admm_xspec b");
  need(h, 2 * p.kernel_planes * p.plane_complex(), "admm_xspec h");
  need(rdiv, p.kernel_planes * p.plane_complex(), "admm_xspec rdiv");
}

}  // namespace stinr
