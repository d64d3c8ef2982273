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

// The view checks of every op (backend_checks.cpp): each view lies inside its buffer and holds
// at least what the op's parameters make it read or write.
void check_pad(const PadParams& p, const View& src, const View& dst);
void check_crop(const CropParams& p, const View& src, const View& dst);
void check_cmul(const CmulParams& p, const View& spec, const View& kernel);
void check_axpby(const AxpbyParams& p, const View& x, const View& y);
void check_fgp_primal(const FgpPrimalParams& p, const View& b, const View& dual, const View& x);
void check_fgp_dual(const FgpDualParams& p, const View& dual_in, const View& x, const View& dual_out);
void check_mlp_forward(const MlpParams& p, const View& in, const View& weights, const View& out);
void check_mlp_backward_data(const MlpParams& p, const View& dout, const View& weights, const View& in,
                             const View& din);
void check_mlp_backward_weights(const MlpGradParams& p, const View& dout, const View& in, const View& grad);
void check_mlp_fused_forward(const MlpFusedParams& p, const View& in, const View& weights, const View& acts);
void check_mlp_fused_backward(const MlpFusedParams& p, const View& weights, const View& acts, const View& deltas,
                              const View& din);
void check_inr_output(const InrOutputParams& p, const View& z, const View& img);
void check_inr_output_backward(const InrOutputParams& p, const View& z, const View& dimg, const View& dz);
void check_adam(const AdamParams& p, const View& grad, const View& param, const View& m, const View& v);
void check_encode(const EncodeParams& p, const View& in, const View& out);
void check_encode_backward(const EncodeParams& p, const View& in, const View& grad_out, const View& grad_in);
void check_admm_tv(const AdmmTvParams& p, const View& x, const View& u, const View& eta);
void check_admm_v(const AdmmVParams& p, const View& mx, const View& y, const View& xi, const View& v);
void check_admm_r(const AdmmRParams& p, const View& x, const View& u, const View& eta, const View& wr);
void check_admm_xspec(const AdmmXspecParams& p, const View& a, const View& b, const View& h, const View& rdiv);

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

  // Kernels (each is shaders/<op>.comp and cpu_ref::<op>; see docs/kernels.md). Each public op
  // checks every view against its parameters (backend_checks.cpp: the same rule and message on
  // every backend, BadInput before anything runs), then calls the backend's do_<op>.
  void pad(const PadParams& p, const View& src, const View& dst) {
    check_pad(p, src, dst);
    do_pad(p, src, dst);
  }
  void crop(const CropParams& p, const View& src, const View& dst) {
    check_crop(p, src, dst);
    do_crop(p, src, dst);
  }
  void cmul(const CmulParams& p, const View& spec, const View& kernel) {
    check_cmul(p, spec, kernel);
    do_cmul(p, spec, kernel);
  }
  void axpby(const AxpbyParams& p, const View& x, const View& y) {
    check_axpby(p, x, y);
    do_axpby(p, x, y);
  }
  void fgp_primal(const FgpPrimalParams& p, const View& b, const View& dual, const View& x) {
    check_fgp_primal(p, b, dual, x);
    do_fgp_primal(p, b, dual, x);
  }
  void fgp_dual(const FgpDualParams& p, const View& dual_in, const View& x, const View& dual_out) {
    check_fgp_dual(p, dual_in, x, dual_out);
    do_fgp_dual(p, dual_in, x, dual_out);
  }
  void mlp_forward(const MlpParams& p, const View& in, const View& weights, const View& out) {
    check_mlp_forward(p, in, weights, out);
    do_mlp_forward(p, in, weights, out);
  }
  void mlp_backward_data(const MlpParams& p, const View& dout, const View& weights, const View& in, const View& din) {
    check_mlp_backward_data(p, dout, weights, in, din);
    do_mlp_backward_data(p, dout, weights, in, din);
  }
  void mlp_backward_weights(const MlpGradParams& p, const View& dout, const View& in, const View& grad) {
    check_mlp_backward_weights(p, dout, in, grad);
    do_mlp_backward_weights(p, dout, in, grad);
  }
  void mlp_fused_forward(const MlpFusedParams& p, const View& in, const View& weights, const View& acts) {
    check_mlp_fused_forward(p, in, weights, acts);
    do_mlp_fused_forward(p, in, weights, acts);
  }
  void mlp_fused_backward(const MlpFusedParams& p, const View& weights, const View& acts, const View& deltas,
                          const View& din) {
    check_mlp_fused_backward(p, weights, acts, deltas, din);
    do_mlp_fused_backward(p, weights, acts, deltas, din);
  }
  void inr_output(const InrOutputParams& p, const View& z, const View& img) {
    check_inr_output(p, z, img);
    do_inr_output(p, z, img);
  }
  void inr_output_backward(const InrOutputParams& p, const View& z, const View& dimg, const View& dz) {
    check_inr_output_backward(p, z, dimg, dz);
    do_inr_output_backward(p, z, dimg, dz);
  }
  void adam(const AdamParams& p, const View& grad, const View& param, const View& m, const View& v) {
    check_adam(p, grad, param, m, v);
    do_adam(p, grad, param, m, v);
  }
  void encode(const EncodeParams& p, const View& in, const View& out) {
    check_encode(p, in, out);
    do_encode(p, in, out);
  }
  void encode_backward(const EncodeParams& p, const View& in, const View& grad_out, const View& grad_in) {
    check_encode_backward(p, in, grad_out, grad_in);
    do_encode_backward(p, in, grad_out, grad_in);
  }
  void admm_tv(const AdmmTvParams& p, const View& x, const View& u, const View& eta) {
    check_admm_tv(p, x, u, eta);
    do_admm_tv(p, x, u, eta);
  }
  void admm_v(const AdmmVParams& p, const View& mx, const View& y, const View& xi, const View& v) {
    check_admm_v(p, mx, y, xi, v);
    do_admm_v(p, mx, y, xi, v);
  }
  void admm_r(const AdmmRParams& p, const View& x, const View& u, const View& eta, const View& wr) {
    check_admm_r(p, x, u, eta, wr);
    do_admm_r(p, x, u, eta, wr);
  }
  void admm_xspec(const AdmmXspecParams& p, const View& a, const View& b, const View& h, const View& rdiv) {
    check_admm_xspec(p, a, b, h, rdiv);
    do_admm_xspec(p, a, b, h, rdiv);
  }

  virtual std::unique_ptr<FftPlan> make_fft(const FftShape& s) = 0;

  // Per-op time since the last reset, keyed by op name.
  virtual std::map<std::string, OpTiming> timings() const = 0;
  virtual void reset_timings() = 0;

 protected:
  // The backends' implementations, called only after the views were checked.
  virtual void do_pad(const PadParams& p, const View& src, const View& dst) = 0;
  virtual void do_crop(const CropParams& p, const View& src, const View& dst) = 0;
  virtual void do_cmul(const CmulParams& p, const View& spec, const View& kernel) = 0;
  virtual void do_axpby(const AxpbyParams& p, const View& x, const View& y) = 0;
  virtual void do_fgp_primal(const FgpPrimalParams& p, const View& b, const View& dual, const View& x) = 0;
  virtual void do_fgp_dual(const FgpDualParams& p, const View& dual_in, const View& x, const View& dual_out) = 0;
  virtual void do_mlp_forward(const MlpParams& p, const View& in, const View& weights, const View& out) = 0;
  virtual void do_mlp_backward_data(const MlpParams& p, const View& dout, const View& weights, const View& in,
                                    const View& din) = 0;
  virtual void do_mlp_backward_weights(const MlpGradParams& p, const View& dout, const View& in, const View& grad) = 0;
  virtual void do_mlp_fused_forward(const MlpFusedParams& p, const View& in, const View& weights, const View& acts) = 0;
  virtual void do_mlp_fused_backward(const MlpFusedParams& p, const View& weights, const View& acts, const View& deltas,
                                     const View& din) = 0;
  virtual void do_inr_output(const InrOutputParams& p, const View& z, const View& img) = 0;
  virtual void do_inr_output_backward(const InrOutputParams& p, const View& z, const View& dimg, const View& dz) = 0;
  virtual void do_adam(const AdamParams& p, const View& grad, const View& param, const View& m, const View& v) = 0;
  virtual void do_encode(const EncodeParams& p, const View& in, const View& out) = 0;
  virtual void do_encode_backward(const EncodeParams& p, const View& in, const View& grad_out, const View& grad_in) = 0;
  virtual void do_admm_tv(const AdmmTvParams& p, const View& x, const View& u, const View& eta) = 0;
  virtual void do_admm_v(const AdmmVParams& p, const View& mx, const View& y, const View& xi, const View& v) = 0;
  virtual void do_admm_r(const AdmmRParams& p, const View& x, const View& u, const View& eta, const View& wr) = 0;
  virtual void do_admm_xspec(const AdmmXspecParams& p, const View& a, const View& b, const View& h,
                             const View& rdiv) = 0;
};

}  // namespace stinr
