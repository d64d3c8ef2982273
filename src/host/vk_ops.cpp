// The Vulkan backend's ops: each row of the op list a dispatch of its shader on its grid, and the
// chunked weight gradients' two passes.
#include <algorithm>

#include "host/pipelines.hpp"
#include "host/vk_backend.hpp"

namespace stinr::vk {
namespace {

// The chunked weight gradients' pass 1 writes one partial per chunk into a scratch buffer of at
// most kGradScratchFloats floats (32 MiB).
constexpr size_t kGradScratchFloats = size_t(1) << 23;

// Push constants of the weight gradients' pass 1 (shaders/mlp_backward_weights.comp and
// mlp_fused_backward_weights.comp): the op's parameters, then the pass's first chunk and the
// distance between two chunks' partials in the output (0 when the lone chunk goes straight
// into the gradient).
struct MlpGradPass {
  MlpGradParams p;
  uint32_t chunk0, chunk_stride;
};
struct Conv2dGradPass {
  Conv2dParams p;
  uint32_t chunk0, chunk_stride;
};
struct MlpFusedGradPass {
  MlpFusedGradParams p;
  uint32_t chunk0, chunk_stride;
};

}  // namespace

// Every op of the grid list is one dispatch of its shader on the grid its row gives.
#define STINR_VK_GRID_OP(name, P, decl, args, grid, ...)                                  \
  void VulkanBackend::do_##name(const P& p, STINR_UNPAREN decl) {                    \
    dispatch(#name, {STINR_UNPAREN args}, &p, sizeof p, Grid{STINR_UNPAREN grid}); \
  }
STINR_GRID_OPS(STINR_VK_GRID_OP)
#undef STINR_VK_GRID_OP

// The chunked weight gradients: pass 1 writes each chunk's partial sums (a lone chunk straight
// into the gradient), pass 2 (sum_partials) adds them in chunk order.
View VulkanBackend::scratch(size_t n) {
  if (!scratch_ || scratch_->size() < n) {
    sync();  // work already recorded may still use the old buffer
    scratch_.reset();
    scratch_ = alloc(n);
  }
  return View(*scratch_, 0, n);
}
void VulkanBackend::chunked_gradient(uint32_t chunks, size_t floats, uint32_t max_per_pass, const View& grad,
                                     bool accumulate, const GradPass& pass1) {
  // A lone chunk goes straight into the gradient; otherwise each pass's partials go to scratch
  // and sum_partials (pass 2) adds them in chunk order, so the gradient is the same fold
  // whatever the chunks per pass.
  if (chunks <= 1) {
    pass1(0, 1, grad, 0, accumulate);
    return;
  }
  const size_t fit = std::max<size_t>(1, kGradScratchFloats / std::max<size_t>(1, floats));
  const uint32_t per = uint32_t(std::min<size_t>({chunks, fit, grad_chunks_cap_, max_per_pass}));
  const View parts = scratch(floats * per);
  for (uint32_t c0 = 0; c0 < chunks; c0 += per) {
    const uint32_t nc = std::min(per, chunks - c0);
    pass1(c0, nc, parts, uint32_t(floats), false);
    do_sum_partials({uint32_t(floats), nc, accumulate || c0 > 0 ? 1u : 0u}, parts, grad);
  }
}
void VulkanBackend::do_mlp_backward_weights(const MlpGradParams& p, const View& dout, const View& in, const View& grad) {
  // Pass 1: tiles of 64 inputs x 64 outputs, the first also summing the bias (the grid is given
  // in invocations of the 64 x 4 layout), z: a chunk of points.
  const uint64_t gx = tiles64(p.in_dim), gy = tiles64(p.out_dim);
  chunked_gradient(p.chunks(), size_t(p.out_dim) * (p.in_dim + 1), UINT32_MAX, grad, p.accumulate != 0,
                   [&](uint32_t c0, uint32_t nc, const View& out, uint32_t stride, bool acc) {
                     MlpGradPass pass{p, c0, stride};
                     pass.p.accumulate = acc ? 1u : 0u;
                     dispatch("mlp_backward_weights", {dout, in, out}, &pass, sizeof pass,
                              Grid{gx * kLocal2dX, uint32_t(gy * kLocal2dY), nc, p.half});
                   });
}
void VulkanBackend::do_mlp_fused_backward_weights(const MlpFusedGradParams& p, const View& deltas, const View& acts,
                                                  const View& in, const View& grad) {
  // Pass 1: tiles of 64 inputs x 64 outputs of the widest layer, z: (chunk, layer) (tiles past
  // a narrower layer's edge return at once); pass 2 over every layer's weights at once.
  const uint32_t wide_in = std::max(p.net.in_dim, p.net.width), wide_out = std::max(p.net.width, p.net.out_dim);
  const uint64_t gx = tiles64(wide_in), gy = tiles64(wide_out);
  const uint32_t layers = p.net.depth + 1;
  chunked_gradient(p.frames * p.frame_chunks(), p.net.weights(), ctx_->props.limits.maxComputeWorkGroupCount[2] / layers,
                   grad, p.accumulate != 0, [&](uint32_t c0, uint32_t nc, const View& out, uint32_t stride, bool acc) {
                     MlpFusedGradPass pass{p, c0, stride};
                     pass.p.accumulate = acc ? 1u : 0u;
                     dispatch("mlp_fused_backward_weights", {deltas, acts, in, out}, &pass, sizeof pass,
                              Grid{gx * kLocal2dX, uint32_t(gy * kLocal2dY), nc * layers, p.net.half});
                   });
}
void VulkanBackend::do_conv2d_backward_weights(const Conv2dParams& p, const View& dout, const View& in, const View& grad) {
  // Pass 1 over chunks of output rows (a lone chunk straight into grad), pass 2 sum_partials.
  chunked_gradient(p.grad_chunks(), p.weights(), UINT32_MAX, grad, p.accumulate != 0,
                   [&](uint32_t c0, uint32_t nc, const View& out, uint32_t stride, bool acc) {
                     Conv2dGradPass pass{p, c0, stride};
                     pass.p.accumulate = acc ? 1u : 0u;
                     dispatch("conv2d_backward_weights", {dout, in, out}, &pass, sizeof pass, Grid{uint64_t(nc) * p.weights()});
                   });
}

}  // namespace stinr::vk
