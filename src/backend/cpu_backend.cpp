#include "backend/cpu_backend.hpp"

#include <chrono>
#include <cstring>
#include <new>
#include <vector>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr {
namespace {

class CpuBuffer final : public Buffer {
 public:
  explicit CpuBuffer(size_t n) : Buffer(n), data(n) {}
  std::vector<float> data;
};

// Views reach the ops already checked (Backend's public ops); upload and download check here.
float* ptr(const View& v) {
  auto* b = static_cast<CpuBuffer*>(v.buf);
  if (!b || v.offset > b->size() || v.count > b->size() - v.offset) bad_input("cpu backend: view out of range");
  return b->data.data() + v.offset;
}

class CpuBackend;

class CpuFft final : public FftPlan {
 public:
  CpuFft(CpuBackend& be, const FftShape& s) : be_(be), s_(s) {}
  const FftShape& shape() const override { return s_; }
  void forward(const View& d) override;
  void inverse(const View& d) override;

 private:
  CpuBackend& be_;
  FftShape s_;
};

class CpuBackend final : public Backend {
 public:
  BackendKind kind() const override { return BackendKind::Cpu; }
  std::string device_name() const override {
    return "cpu_ref (" + std::to_string(cpu_threads()) + " threads, " + cpu_ref::mlp_vector_path() + ")";
  }
  uint64_t memory_bytes() const override { return available_host_memory_bytes(); }
  BufferPtr alloc(size_t n) override {
    try {
      return std::make_unique<CpuBuffer>(n);
    } catch (const std::bad_alloc&) {
      throw Error(ErrorKind::OutOfResources, "cpu backend: cannot allocate " + std::to_string(n * 4 >> 20) + " MiB");
    }
  }
  void upload(const View& dst, const float* src) override { std::memcpy(ptr(dst), src, dst.count * sizeof(float)); }
  void download(const View& src, float* dst) override { std::memcpy(dst, ptr(src), src.count * sizeof(float)); }
  void sync() override {}

  void do_pad(const PadParams& p, const View& src, const View& dst) override {
    timed("pad", [&] { cpu_ref::pad(p, ptr(src), ptr(dst)); });
  }
  void do_crop(const CropParams& p, const View& src, const View& dst) override {
    timed("crop", [&] { cpu_ref::crop(p, ptr(src), ptr(dst)); });
  }
  void do_cmul(const CmulParams& p, const View& spec, const View& kernel) override {
    timed("cmul", [&] { cpu_ref::cmul(p, ptr(spec), ptr(kernel)); });
  }
  void do_axpby(const AxpbyParams& p, const View& x, const View& y) override {
    timed("axpby", [&] { cpu_ref::axpby(p, ptr(x), ptr(y)); });
  }
  void do_fma_peak(const FmaPeakParams& p, const View& x, const View& y) override {
    timed("fma_peak", [&] { cpu_ref::fma_peak(p, ptr(x), ptr(y)); });
  }
  void do_vmul(const VmulParams& p, const View& w, const View& y) override {
    timed("vmul", [&] { cpu_ref::vmul(p, ptr(w), ptr(y)); });
  }
  void do_fgp_primal(const FgpPrimalParams& p, const View& b, const View& dual, const View& x) override {
    timed("fgp_primal", [&] { cpu_ref::fgp_primal(p, ptr(b), ptr(dual), ptr(x)); });
  }
  void do_fgp_dual(const FgpDualParams& p, const View& dual_in, const View& x, const View& dual_out) override {
    timed("fgp_dual", [&] { cpu_ref::fgp_dual(p, ptr(dual_in), ptr(x), ptr(dual_out)); });
  }
  void do_mlp_forward(const MlpParams& p, const View& in, const View& weights, const View& out) override {
    timed("mlp_forward", [&] { cpu_ref::mlp_forward(p, ptr(in), ptr(weights), ptr(out)); });
  }
  void do_mlp_backward_data(const MlpParams& p, const View& dout, const View& weights, const View& in,
                            const View& din) override {
    timed("mlp_backward_data", [&] { cpu_ref::mlp_backward_data(p, ptr(dout), ptr(weights), ptr(in), ptr(din)); });
  }
  void do_mlp_fused_forward(const MlpFusedParams& p, const View& in, const View& weights, const View& acts) override {
    timed("mlp_fused_forward", [&] { cpu_ref::mlp_fused_forward(p, ptr(in), ptr(weights), ptr(acts)); });
  }
  void do_mlp_fused_backward(const MlpFusedParams& p, const View& weights, const View& acts, const View& deltas,
                             const View& din) override {
    timed("mlp_fused_backward",
          [&] { cpu_ref::mlp_fused_backward(p, ptr(weights), ptr(acts), ptr(deltas), ptr(din)); });
  }
  void do_mlp_backward_weights(const MlpGradParams& p, const View& dout, const View& in, const View& grad) override {
    timed("mlp_backward_weights", [&] { cpu_ref::mlp_backward_weights(p, ptr(dout), ptr(in), ptr(grad)); });
  }
  void do_mlp_fused_backward_weights(const MlpFusedGradParams& p, const View& deltas, const View& acts, const View& in,
                                     const View& grad) override {
    timed("mlp_fused_backward_weights",
          [&] { cpu_ref::mlp_fused_backward_weights(p, ptr(deltas), ptr(acts), ptr(in), ptr(grad)); });
  }
  void do_tv_grad(const TvGradParams& p, const View& x, const View& g) override {
    timed("tv_grad", [&] { cpu_ref::tv_grad(p, ptr(x), ptr(g)); });
  }
  void do_motion_tv_grad(const MotionTvGradParams& p, const View& x, const View& g) override {
    timed("motion_tv_grad", [&] { cpu_ref::motion_tv_grad(p, ptr(x), ptr(g)); });
  }
  void do_inr_output(const InrOutputParams& p, const View& z, const View& img) override {
    timed("inr_output", [&] { cpu_ref::inr_output(p, ptr(z), ptr(img)); });
  }
  void do_inr_output_backward(const InrOutputParams& p, const View& z, const View& dimg, const View& dz) override {
    timed("inr_output_backward", [&] { cpu_ref::inr_output_backward(p, ptr(z), ptr(dimg), ptr(dz)); });
  }
  void do_adam(const AdamParams& p, const View& grad, const View& param, const View& m, const View& v) override {
    timed("adam", [&] { cpu_ref::adam(p, ptr(grad), ptr(param), ptr(m), ptr(v)); });
  }
  void do_encode(const EncodeParams& p, const View& in, const View& out) override {
    timed("encode", [&] { cpu_ref::encode(p, ptr(in), ptr(out)); });
  }
  void do_hash_encode(const HashEncodeParams& p, const View& in, const View& table, const View& out) override {
    timed("hash_encode", [&] { cpu_ref::hash_encode(p, ptr(in), ptr(table), ptr(out)); });
  }
  void do_hash_encode_backward(const HashEncodeParams& p, const View& in, const View& grad_out, const View& accum) override {
    timed("hash_encode_backward", [&] { cpu_ref::hash_encode_backward(p, ptr(in), ptr(grad_out), ptr(accum)); });
  }
  void do_hash_encode_backward_input(const HashEncodeParams& p, const View& in, const View& table, const View& grad_out,
                                     const View& grad_in) override {
    timed("hash_encode_backward_input",
          [&] { cpu_ref::hash_encode_backward_input(p, ptr(in), ptr(table), ptr(grad_out), ptr(grad_in)); });
  }
  void do_sum_partials(const SumPartialsParams& p, const View& parts, const View& out) override {
    timed("sum_partials", [&] { cpu_ref::sum_partials(p, ptr(parts), ptr(out)); });
  }
  void do_conv2d(const Conv2dParams& p, const View& in, const View& weights, const View& out) override {
    timed("conv2d", [&] { cpu_ref::conv2d(p, ptr(in), ptr(weights), ptr(out)); });
  }
  void do_conv2d_backward_data(const Conv2dParams& p, const View& dout, const View& weights, const View& din) override {
    timed("conv2d_backward_data", [&] { cpu_ref::conv2d_backward_data(p, ptr(dout), ptr(weights), ptr(din)); });
  }
  void do_conv2d_backward_weights(const Conv2dParams& p, const View& dout, const View& in, const View& grad) override {
    timed("conv2d_backward_weights", [&] { cpu_ref::conv2d_backward_weights(p, ptr(dout), ptr(in), ptr(grad)); });
  }
  void do_leaky_relu(const LeakyReluParams& p, const View& x, const View& y) override {
    timed("leaky_relu", [&] { cpu_ref::leaky_relu(p, ptr(x), ptr(y)); });
  }
  void do_leaky_relu_backward(const LeakyReluParams& p, const View& x, const View& dy, const View& dx) override {
    timed("leaky_relu_backward", [&] { cpu_ref::leaky_relu_backward(p, ptr(x), ptr(dy), ptr(dx)); });
  }
  void do_batch_norm(const BatchNormParams& p, const View& x, const View& affine, const View& y, const View& stats) override {
    timed("batch_norm", [&] { cpu_ref::batch_norm(p, ptr(x), ptr(affine), ptr(y), ptr(stats)); });
  }
  void do_batch_norm_backward(const BatchNormParams& p, const View& x, const View& stats, const View& grad, const View& dy) override {
    timed("batch_norm_backward", [&] { cpu_ref::batch_norm_backward(p, ptr(x), ptr(stats), ptr(grad), ptr(dy)); });
  }
  void do_upsample2x(const UpsampleParams& p, const View& in, const View& out) override {
    timed("upsample2x", [&] { cpu_ref::upsample2x(p, ptr(in), ptr(out)); });
  }
  void do_upsample2x_backward(const UpsampleParams& p, const View& dout, const View& din) override {
    timed("upsample2x_backward", [&] { cpu_ref::upsample2x_backward(p, ptr(dout), ptr(din)); });
  }
  void do_pack_half(const PackHalfParams& p, const View& in, const View& out) override {
    timed("pack_half", [&] { cpu_ref::pack_half(p, ptr(in), ptr(out)); });
  }
  void do_hash_grad_finalize(const HashGradParams& p, const View& accum, const View& grad) override {
    timed("hash_grad_finalize", [&] { cpu_ref::hash_grad_finalize(p, ptr(accum), ptr(grad)); });
  }
  void do_encode_backward(const EncodeParams& p, const View& in, const View& grad_out, const View& grad_in) override {
    timed("encode_backward", [&] { cpu_ref::encode_backward(p, ptr(in), ptr(grad_out), ptr(grad_in)); });
  }
  void do_admm_tv(const AdmmTvParams& p, const View& x, const View& u, const View& eta) override {
    timed("admm_tv", [&] { cpu_ref::admm_tv(p, ptr(x), ptr(u), ptr(eta)); });
  }
  void do_admm_v(const AdmmVParams& p, const View& mx, const View& y, const View& xi, const View& v) override {
    timed("admm_v", [&] { cpu_ref::admm_v(p, ptr(mx), ptr(y), ptr(xi), ptr(v)); });
  }
  void do_admm_r(const AdmmRParams& p, const View& x, const View& u, const View& eta, const View& wr) override {
    timed("admm_r", [&] { cpu_ref::admm_r(p, ptr(x), ptr(u), ptr(eta), ptr(wr)); });
  }
  void do_admm_xspec(const AdmmXspecParams& p, const View& a, const View& b, const View& h, const View& rdiv) override {
    timed("admm_xspec", [&] { cpu_ref::admm_xspec(p, ptr(a), ptr(b), ptr(h), ptr(rdiv)); });
  }
  std::unique_ptr<FftPlan> make_fft(const FftShape& s) override { return std::make_unique<CpuFft>(*this, s); }
  std::map<std::string, OpTiming> timings() const override { return timings_; }
  void reset_timings() override { timings_.clear(); }

  template <class F>
  void timed(const char* name, F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    auto& t = timings_[name];
    t.count++;
    t.total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  std::map<std::string, OpTiming> timings_;
};

void CpuFft::forward(const View& d) {
  if (d.count < s_.floats()) bad_input("cpu fft: buffer too small for plan");
  if (d.offset != 0) bad_input("fft2_r2c: FFT views must start at offset 0 of their buffer");
  be_.timed("fft2_r2c", [&] { cpu_ref::fft2_r2c(s_, ptr(d)); });
}
void CpuFft::inverse(const View& d) {
  if (d.count < s_.floats()) bad_input("cpu fft: buffer too small for plan");
  if (d.offset != 0) bad_input("fft2_c2r: FFT views must start at offset 0 of their buffer");
  be_.timed("fft2_c2r", [&] { cpu_ref::fft2_c2r(s_, ptr(d)); });
}

}  // namespace

std::unique_ptr<Backend> make_cpu_backend() { return std::make_unique<CpuBackend>(); }

}  // namespace stinr
