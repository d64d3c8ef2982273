#pragma once
// The backend interface: one table of ops over buffers the backend owns. Algorithms
// (src/recon) are written once against this and never include a Vulkan header or branch on
// the backend. Two implementations: CpuBackend (src/backend/cpu_backend.*, calling
// src/cpu_ref) and VulkanBackend (src/host, one shaders/<op>.comp per op).
//
// Execution model: ops are recorded in call order and may run asynchronously; download()
// and sync() wait for everything recorded before them. The CPU backend runs each op at once.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "ops/op_params.hpp"

namespace stinr {

class Buffer {
 public:
  virtual ~Buffer() = default;
  size_t size() const { return size_; }  // in floats

 protected:
  explicit Buffer(size_t n) : size_(n) {}
  size_t size_;
};
using BufferPtr = std::unique_ptr<Buffer>;

// A window [offset, offset + count) of a buffer, in floats. Ops take views so that callers
// (the kernel check's guard zones, frame batches) can address part of an allocation.
struct View {
  Buffer* buf = nullptr;
  size_t offset = 0;
  size_t count = 0;
  View() = default;
  View(Buffer& b) : buf(&b), offset(0), count(b.size()) {}
  View(Buffer& b, size_t off, size_t n) : buf(&b), offset(off), count(n) {}
  View sub(size_t off, size_t n) const { return View(*buf, offset + off, n); }
};

// Batched in-place 2-D real FFT on the packed R2C layout of op_params.hpp (FftShape).
// forward: real -> half spectrum; inverse: half spectrum -> real, unnormalised (scaled by
// nx * ny), as FFTW and VkFFT define it. The view must start at offset 0 of its
// buffer (VkFFT 1.2.26 ignored launch-time offsets when we tried them).
class FftPlan {
 public:
  virtual ~FftPlan() = default;
  virtual const FftShape& shape() const = 0;
  virtual void forward(const View& data) = 0;
  virtual void inverse(const View& data) = 0;
};

struct OpTiming {
  long count = 0;
  double total_ms = 0;  // device time where the backend has timestamps, else wall time
};

// Every kernel op, once: its name, its parameter struct, its views as declared and as passed.
// The checks, the public ops and the backends' do_<op> declarations below are generated from
// it, so an op is added in one place (and a backend that lacks its do_<op> does not compile).
// clang-format off
#define STINR_BACKEND_OPS(X) \
  X(pad, PadParams, (const View& src, const View& dst), (src, dst)) \
  X(crop, CropParams, (const View& src, const View& dst), (src, dst)) \
  X(cmul, CmulParams, (const View& spec, const View& kernel), (spec, kernel)) \
  X(axpby, AxpbyParams, (const View& x, const View& y), (x, y)) \
  X(vmul, VmulParams, (const View& w, const View& y), (w, y)) \
  X(fma_peak, FmaPeakParams, (const View& x, const View& y), (x, y)) \
  X(fgp_primal, FgpPrimalParams, (const View& b, const View& dual, const View& x), (b, dual, x)) \
  X(fgp_dual, FgpDualParams, (const View& dual_in, const View& x, const View& dual_out), (dual_in, x, dual_out)) \
  X(mlp_forward, MlpParams, (const View& in, const View& weights, const View& out), (in, weights, out)) \
  X(mlp_backward_data, MlpParams, (const View& dout, const View& weights, const View& in, const View& din), (dout, weights, in, din)) \
  X(mlp_backward_weights, MlpGradParams, (const View& dout, const View& in, const View& grad), (dout, in, grad)) \
  X(mlp_fused_forward, MlpFusedParams, (const View& in, const View& weights, const View& acts), (in, weights, acts)) \
  X(mlp_fused_backward, MlpFusedParams, (const View& weights, const View& acts, const View& deltas, const View& din), (weights, acts, deltas, din)) \
  X(mlp_fused_backward_weights, MlpFusedGradParams, (const View& deltas, const View& acts, const View& in, const View& grad), (deltas, acts, in, grad)) \
  X(sum_partials, SumPartialsParams, (const View& parts, const View& out), (parts, out)) \
  X(pack_half, PackHalfParams, (const View& in, const View& out), (in, out)) \
  X(conv2d, Conv2dParams, (const View& in, const View& weights, const View& out), (in, weights, out)) \
  X(conv2d_backward_data, Conv2dParams, (const View& dout, const View& weights, const View& din), (dout, weights, din)) \
  X(conv2d_backward_weights, Conv2dParams, (const View& dout, const View& in, const View& grad), (dout, in, grad)) \
  X(leaky_relu, LeakyReluParams, (const View& x, const View& y), (x, y)) \
  X(leaky_relu_backward, LeakyReluParams, (const View& x, const View& dy, const View& dx), (x, dy, dx)) \
  X(batch_norm, BatchNormParams, (const View& x, const View& affine, const View& y, const View& stats), (x, affine, y, stats)) \
  X(batch_norm_backward, BatchNormParams, (const View& x, const View& stats, const View& grad, const View& dy), (x, stats, grad, dy)) \
  X(upsample2x, UpsampleParams, (const View& in, const View& out), (in, out)) \
  X(upsample2x_backward, UpsampleParams, (const View& dout, const View& din), (dout, din)) \
  X(inr_output, InrOutputParams, (const View& z, const View& img), (z, img)) \
  X(inr_output_backward, InrOutputParams, (const View& z, const View& dimg, const View& dz), (z, dimg, dz)) \
  X(tv_grad, TvGradParams, (const View& x, const View& g), (x, g)) \
  X(motion_tv_grad, MotionTvGradParams, (const View& x, const View& g), (x, g)) \
  X(adam, AdamParams, (const View& grad, const View& param, const View& m, const View& v), (grad, param, m, v)) \
  X(encode, EncodeParams, (const View& in, const View& out), (in, out)) \
  X(encode_backward, EncodeParams, (const View& in, const View& grad_out, const View& grad_in), (in, grad_out, grad_in)) \
  X(hash_encode, HashEncodeParams, (const View& in, const View& table, const View& out), (in, table, out)) \
  X(hash_encode_backward, HashEncodeParams, (const View& in, const View& grad_out, const View& accum), (in, grad_out, accum)) \
  X(hash_encode_backward_input, HashEncodeParams, (const View& in, const View& table, const View& grad_out, const View& grad_in), (in, table, grad_out, grad_in)) \
  X(hash_grad_finalize, HashGradParams, (const View& accum, const View& grad), (accum, grad)) \
  X(admm_tv, AdmmTvParams, (const View& x, const View& u, const View& eta), (x, u, eta)) \
  X(admm_v, AdmmVParams, (const View& mx, const View& y, const View& xi, const View& v), (mx, y, xi, v)) \
  X(admm_r, AdmmRParams, (const View& x, const View& u, const View& eta, const View& wr), (x, u, eta, wr)) \
  X(admm_xspec, AdmmXspecParams, (const View& a, const View& b, const View& h, const View& rdiv), (a, b, h, rdiv))
// clang-format on
#define STINR_UNPAREN(...) __VA_ARGS__

// The view checks of every op (backend_checks.cpp): each view lies inside its buffer and holds
// at least what the op's parameters make it read or write.
#define STINR_DECLARE_CHECK(name, P, decl, args) void check_##name(const P& p, STINR_UNPAREN decl);
STINR_BACKEND_OPS(STINR_DECLARE_CHECK)
#undef STINR_DECLARE_CHECK

// The hash grid's shape (levels, table size, resolutions) that its kernels' 32-bit index
// arithmetic holds; BadInput otherwise. Checked by the hash_* ops and by their callers up front.
void check_hash_encode_shape(const HashEncodeParams& p);

enum class BackendKind { Cpu, Vulkan };

class Backend {
 public:
  virtual ~Backend() = default;
  virtual BackendKind kind() const = 0;
  std::string kind_name() const { return kind() == BackendKind::Cpu ? "cpu" : "vulkan"; }
  virtual std::string device_name() const = 0;
  // Bytes its buffers can be given now, for the memory budget checked before a run allocates:
  // the CPU backend the machine's available memory; Vulkan the heap its buffers come from
  // (bounded by the machine's available memory on a CPU or integrated device). 0: unknown.
  virtual uint64_t memory_bytes() const = 0;

  // Memory. alloc returns a zero-filled buffer, or throws Error(OutOfResources) when the
  // device cannot hold n floats.
  virtual BufferPtr alloc(size_t n) = 0;
  virtual void upload(const View& dst, const float* src) = 0;
  virtual void download(const View& src, float* dst) = 0;
  virtual void sync() = 0;

  // Kernels (each is shaders/<op>.comp and cpu_ref::<op>; see docs/kernels.md). Each public op
  // checks every view against its parameters (backend_checks.cpp: the same rule and message on
  // every backend, BadInput before anything runs), then calls the backend's do_<op>.
#define STINR_PUBLIC_OP(name, P, decl, args) \
  void name(const P& p, STINR_UNPAREN decl) {  \
    check_##name(p, STINR_UNPAREN args);       \
    do_##name(p, STINR_UNPAREN args);          \
  }
  STINR_BACKEND_OPS(STINR_PUBLIC_OP)
#undef STINR_PUBLIC_OP

  virtual std::unique_ptr<FftPlan> make_fft(const FftShape& s) = 0;

  // Per-op time since the last reset, keyed by op name.
  virtual std::map<std::string, OpTiming> timings() const = 0;
  virtual void reset_timings() = 0;

 protected:
  // The backends' implementations, called only after the views were checked.
#define STINR_DECLARE_IMPL(name, P, decl, args) virtual void do_##name(const P& p, STINR_UNPAREN decl) = 0;
  STINR_BACKEND_OPS(STINR_DECLARE_IMPL)
#undef STINR_DECLARE_IMPL
};

}  // namespace stinr
