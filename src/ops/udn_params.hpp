#pragma once
// The parameters of the untrained network's layers: convolution, batch norm, leaky ReLU and
// upsampling (included by ops/op_params.hpp, where the op list names their ops). The
// push-constant layouts are mirrored in shaders/common/*.glsl: the static_asserts pin the sizes.
#include <cstddef>
#include <cstdint>

namespace stinr {

// 2-D convolution of one image's planes (the untrained network's layers, issue 13): in is cin
// planes of h x w, out cout planes of oh x ow, the weights W (cout x cin x k x k, row-major)
// then b (cout), as MlpParams' W then b. k = 1 or 3, padded by k / 2 by reflection (row -1
// reads row 1, row h reads row h - 2), stride 1 or 2: oh = ceil(h / stride). Every sum runs in
// a fixed order, each product and sum rounded on its own:
//   conv2d: out[co][y][x] = b[co] + sum over (ci, ky, kx) ascending of
//     W[co][ci][ky][kx] in[ci][r(s y + ky - p)][r(s x + kx - p)];
//   conv2d_backward_data: din[ci][y][x] = sum over (co, ky, kx) ascending, then over the padded
//     rows ry and columns rx that reflect onto (y, x), ascending, of W[co][ci][ky][kx]
//     dout[co][oy][ox], where s oy = ry + p - ky and s ox = rx + p - kx (terms whose (oy, ox)
//     is not an output are absent);
//   conv2d_backward_weights: dW[co][ci][ky][kx] = sum over (oy, ox) of dout[co][oy][ox]
//     in[ci][r(s oy + ky - p)][r(s ox + kx - p)], db[co] = sum of dout[co], in chunks of
//     grad_rows() output rows (about kConvGradChunk pixels, a fixed size, as the MLP weight
//     gradients' chunks): each chunk's partial runs over its pixels in row-major order from
//     zero, the partials fold in ascending chunk order, g = ((g + p_0) + p_1) + ..., from the
//     old gradient when accumulate != 0, else from p_0. (A GPU sums the chunks in parallel; and
//     lavapipe ends an invocation's loops after 65535 iterations, so no invocation may loop over
//     a whole large plane: docs/kernels.md.)
constexpr uint32_t kConvGradChunk = 4096;
struct Conv2dParams {
  uint32_t cin, cout, h, w, k, stride, accumulate;
  uint32_t grad_rows() const { return ow() >= kConvGradChunk ? 1 : kConvGradChunk / ow(); }
  uint32_t grad_chunks() const { return (oh() + grad_rows() - 1) / grad_rows(); }
  uint32_t oh() const { return (h + stride - 1) / stride; }
  uint32_t ow() const { return (w + stride - 1) / stride; }
  uint32_t pad() const { return k / 2; }
  size_t in_size() const { return size_t(cin) * h * w; }
  size_t out_size() const { return size_t(cout) * oh() * ow(); }
  size_t weights() const { return size_t(cout) * (size_t(cin) * k * k + 1); }
};

// Batch normalisation with one image's statistics (the untrained network, batch size 1, as in
// training mode): x is `channels` planes of n values; affine is gamma (channels) then beta.
// One channel at a time, every sum in ascending index order:
//   batch_norm: mean = (sum x) / n; var = (sum (x - mean)^2) / n; inv = 1 / sqrt(var + eps);
//     y = gamma ((x - mean) inv) + beta; stats = mean (channels), inv (channels), (gamma inv) / n
//     (channels), kept for the backward pass.
//   batch_norm_backward: with xh = (x - mean) inv, dgamma = sum dy xh, dbeta = sum dy into
//     grad (dgamma then dbeta), then dy is overwritten by dx = ((gamma inv) / n) ((n dy - dbeta)
//     - xh dgamma) (the gradient through the statistics included): products and sums only, so it
//     is exact on every device; the forward pass's division and sqrt are not.
struct BatchNormParams {
  uint32_t channels, n;
  float eps;
  size_t size() const { return size_t(channels) * n; }
};

// leaky_relu: y[i] = x[i] > 0 ? x[i] : slope x[i]; leaky_relu_backward: dx[i] = x[i] > 0 ?
// dy[i] : slope dy[i] (from the layer's input x). One product at most: exact.
struct LeakyReluParams {
  uint32_t n;
  float slope;
};
// upsample2x: planes of h x w to 2h x 2w, bilinear with half-pixel centres (PyTorch's
// align_corners = False). Along each axis output 2y takes (y - 1, 1/4) and (y, 3/4), output
// 2y + 1 takes (y, 3/4) and (y + 1, 1/4), sources clamped to [0, h - 1]; the value is the sum
// over the row taps, then the column taps, in that order, of (wy wx) in[ry][rx], the weight
// product exact. upsample2x_backward: its adjoint, din[y][x] = sum over the output rows that
// reference y (ascending, then their taps in order), then the columns likewise, of (wy wx)
// dout[Y][X].
struct UpsampleParams {
  uint32_t planes, h, w;
  size_t in_size() const { return size_t(planes) * h * w; }
  size_t out_size() const { return 4 * in_size(); }
};

static_assert(sizeof(Conv2dParams) == 28 && sizeof(BatchNormParams) == 12 && sizeof(LeakyReluParams) == 8 &&
              sizeof(UpsampleParams) == 12, "pushed as is");

}  // namespace stinr
