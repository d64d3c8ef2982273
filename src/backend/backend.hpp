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

#include "backend/op_params.hpp"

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

enum class BackendKind { Cpu, Vulkan };

class Backend {
 public:
  virtual ~Backend() = default;
  virtual BackendKind kind() const = 0;
  std::string kind_name() const { return kind() == BackendKind::Cpu ? "cpu" : "vulkan"; }
  virtual std::string device_name() const = 0;

  // Memory. alloc returns a zero-filled buffer, or throws Error(OutOfResources) when the
  // device cannot hold n floats.
  virtual BufferPtr alloc(size_t n) = 0;
  virtual void upload(const View& dst, const float* src) = 0;
  virtual void download(const View& src, float* dst) = 0;
  virtual void sync() = 0;

  // Kernels (each is shaders/<op>.comp and cpu_ref::<op>; see docs/kernels.md).
  virtual void pad(const PadParams& p, const View& src, const View& dst) = 0;
  virtual void crop(const CropParams& p, const View& src, const View& dst) = 0;
  virtual void cmul(const CmulParams& p, const View& spec, const View& kernel) = 0;
  virtual void axpby(const AxpbyParams& p, const View& x, const View& y) = 0;
  virtual void fgp_primal(const FgpPrimalParams& p, const View& b, const View& dual, const View& x) = 0;
  virtual void fgp_dual(const FgpDualParams& p, const View& dual_in, const View& x, const View& dual_out) = 0;
  virtual void mlp_forward(const MlpParams& p, const View& in, const View& weights, const View& out) = 0;
  virtual void mlp_backward_data(const MlpParams& p, const View& dout, const View& weights, const View& in,
                                 const View& din) = 0;
  virtual void mlp_backward_weights(const MlpGradParams& p, const View& dout, const View& in, const View& grad) = 0;
  virtual void mlp_fused_forward(const MlpFusedParams& p, const View& in, const View& weights, const View& acts) = 0;
  virtual void mlp_fused_backward(const MlpFusedParams& p, const View& weights, const View& acts, const View& deltas,
                                  const View& din) = 0;
  virtual void inr_output(const InrOutputParams& p, const View& z, const View& img) = 0;
  virtual void inr_output_backward(const InrOutputParams& p, const View& z, const View& dimg, const View& dz) = 0;
  virtual void adam(const AdamParams& p, const View& grad, const View& param, const View& m, const View& v) = 0;
  virtual void encode(const EncodeParams& p, const View& in, const View& out) = 0;
  virtual void encode_backward(const EncodeParams& p, const View& in, const View& grad_out, const View& grad_in) = 0;
  virtual void admm_tv(const AdmmTvParams& p, const View& x, const View& u, const View& eta) = 0;
  virtual void admm_v(const AdmmVParams& p, const View& mx, const View& y, const View& xi, const View& v) = 0;
  virtual void admm_r(const AdmmRParams& p, const View& x, const View& u, const View& eta, const View& wr) = 0;
  virtual void admm_xspec(const AdmmXspecParams& p, const View& a, const View& b, const View& h, const View& rdiv) = 0;

  virtual std::unique_ptr<FftPlan> make_fft(const FftShape& s) = 0;

  // Per-op time since the last reset, keyed by op name.
  virtual std::map<std::string, OpTiming> timings() const = 0;
  virtual void reset_timings() = 0;
};

}  // namespace stinr
