#include "backend/cpu_backend.hpp"

#include <chrono>
#include <cstring>
#include <new>
#include <vector>

#include "core/error.hpp"
#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr {
namespace {

class CpuBuffer final : public Buffer {
 public:
  explicit CpuBuffer(size_t n) : Buffer(n), data(n) {}
  std::vector<float> data;
};

float* ptr(const View& v) {
  auto* b = static_cast<CpuBuffer*>(v.buf);
  if (v.offset + v.count > b->size()) bad_input("cpu backend: view out of range");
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
    return "cpu_ref (" + std::to_string(cpu_threads()) + " threads)";
  }
  BufferPtr alloc(size_t n) override {
    try {
      return std::make_unique<CpuBuffer>(n);
    } catch (const std::bad_alloc&) {
      throw Error(ErrorKind::OutOfResources,
                  "cpu backend: cannot allocate " + std::to_string(n * 4 >> 20) + " MiB");
    }
  }
  void upload(const View& dst, const float* src) override {
    std::memcpy(ptr(dst), src, dst.count * sizeof(float));
  }
  void download(const View& src, float* dst) override {
    std::memcpy(dst, ptr(src), src.count * sizeof(float));
  }
  void sync() override {}

  void pad(const PadParams& p, const View& src, const View& dst) override {
    need(dst, size_t(p.planes) * p.dst_h * p.dst_stride, "pad dst");
    need(src, size_t(p.planes) * p.src_h * p.src_w, "pad src");
    timed("pad", [&] { cpu_ref::pad(p, ptr(src), ptr(dst)); });
  }
  void crop(const CropParams& p, const View& src, const View& dst) override {
    need(dst, size_t(p.planes) * p.h * p.w, "crop dst");
    need(src, size_t(p.planes) * p.src_h * p.src_stride, "crop src");
    timed("crop", [&] { cpu_ref::crop(p, ptr(src), ptr(dst)); });
  }
  void cmul(const CmulParams& p, const View& spec, const View& kernel) override {
    need(spec, 2ull * p.planes * p.plane_complex(), "cmul spec");
    need(kernel, 2ull * p.kernel_planes * p.plane_complex(), "cmul kernel");
    timed("cmul", [&] { cpu_ref::cmul(p, ptr(spec), ptr(kernel)); });
  }
  void axpby(const AxpbyParams& p, const View& x, const View& y) override {
    need(x, p.n, "axpby x");
    need(y, p.n, "axpby y");
    timed("axpby", [&] { cpu_ref::axpby(p, ptr(x), ptr(y)); });
  }
  void fgp_primal(const FgpPrimalParams& p, const View& b, const View& dual, const View& x) override {
    const size_t n = size_t(p.planes) * p.h * p.w;
    need(b, n, "fgp_primal b");
    need(dual, 2 * n, "fgp_primal dual");
    need(x, n, "fgp_primal x");
    timed("fgp_primal", [&] { cpu_ref::fgp_primal(p, ptr(b), ptr(dual), ptr(x)); });
  }
  void fgp_dual(const FgpDualParams& p, const View& dual_in, const View& x, const View& dual_out) override {
    const size_t n = size_t(p.planes) * p.h * p.w;
    need(dual_in, 2 * n, "fgp_dual dual_in");
    need(x, n, "fgp_dual x");
    need(dual_out, 2 * n, "fgp_dual dual_out");
    timed("fgp_dual", [&] { cpu_ref::fgp_dual(p, ptr(dual_in), ptr(x), ptr(dual_out)); });
  }
  void mlp_forward(const MlpParams& p, const View& in, const View& weights, const View& out) override {
    need(in, rows(p.n, p.in_stride, p.in_dim), "mlp_forward in");
    need(weights, p.weights(), "mlp_forward weights");
    need(out, rows(p.n, p.out_stride, p.out_dim), "mlp_forward out");
    timed("mlp_forward", [&] { cpu_ref::mlp_forward(p, ptr(in), ptr(weights), ptr(out)); });
  }
  void mlp_backward_data(const MlpParams& p, const View& dout, const View& weights, const View& in,
                         const View& din) override {
    need(dout, rows(p.n, p.out_stride, p.out_dim), "mlp_backward_data dout");
    need(weights, p.weights(), "mlp_backward_data weights");
    need(in, rows(p.n, p.in_stride, p.in_dim), "mlp_backward_data in");
    need(din, rows(p.n, p.in_stride, p.in_dim), "mlp_backward_data din");
    timed("mlp_backward_data", [&] { cpu_ref::mlp_backward_data(p, ptr(dout), ptr(weights), ptr(in), ptr(din)); });
  }
  void mlp_fused_forward(const MlpFusedParams& p, const View& in, const View& weights, const View& acts) override {
    fused_fits(p, "mlp_fused_forward");
    need(in, size_t(p.n) * p.in_dim, "mlp_fused_forward in");
    need(weights, p.weights(), "mlp_fused_forward weights");
    need(acts, p.acts(), "mlp_fused_forward acts");
    timed("mlp_fused_forward", [&] { cpu_ref::mlp_fused_forward(p, ptr(in), ptr(weights), ptr(acts)); });
  }
  void mlp_fused_backward(const MlpFusedParams& p, const View& weights, const View& acts, const View& deltas,
                          const View& din) override {
    fused_fits(p, "mlp_fused_backward");
    need(weights, p.weights(), "mlp_fused_backward weights");
    need(acts, p.acts(), "mlp_fused_backward acts");
    need(deltas, p.acts(), "mlp_fused_backward deltas");
    need(din, size_t(p.n) * p.in_dim, "mlp_fused_backward din");
    timed("mlp_fused_backward", [&] { cpu_ref::mlp_fused_backward(p, ptr(weights), ptr(acts), ptr(deltas), ptr(din)); });
  }
  void mlp_backward_weights(const MlpGradParams& p, const View& dout, const View& in, const View& grad) override {
    need(dout, rows(p.n, p.out_stride, p.out_dim), "mlp_backward_weights dout");
    need(in, rows(p.n, p.in_stride, p.in_dim), "mlp_backward_weights in");
    need(grad, size_t(p.out_dim) * (p.in_dim + 1), "mlp_backward_weights grad");
    timed("mlp_backward_weights", [&] { cpu_ref::mlp_backward_weights(p, ptr(dout), ptr(in), ptr(grad)); });
  }
  void inr_output(const InrOutputParams& p, const View& z, const View& img) override {
    need(z, size_t(p.n) * p.channels, "inr_output z");
    need(img, size_t(p.n) * p.channels, "inr_output img");
    timed("inr_output", [&] { cpu_ref::inr_output(p, ptr(z), ptr(img)); });
  }
  void inr_output_backward(const InrOutputParams& p, const View& z, const View& dimg, const View& dz) override {
    need(z, size_t(p.n) * p.channels, "inr_output_backward z");
    need(dimg, size_t(p.n) * p.channels, "inr_output_backward dimg");
    need(dz, size_t(p.n) * p.channels, "inr_output_backward dz");
    timed("inr_output_backward", [&] { cpu_ref::inr_output_backward(p, ptr(z), ptr(dimg), ptr(dz)); });
  }
  void adam(const AdamParams& p, const View& grad, const View& param, const View& m, const View& v) override {
    for (const View* b : {&grad, &param, &m, &v}) need(*b, p.n, "adam buffer");
    timed("adam", [&] { cpu_ref::adam(p, ptr(grad), ptr(param), ptr(m), ptr(v)); });
  }
  void encode(const EncodeParams& p, const View& in, const View& out) override {
    need(in, size_t(p.n) * p.dims, "encode in");
    need(out, p.span(), "encode out");
    timed("encode", [&] { cpu_ref::encode(p, ptr(in), ptr(out)); });
  }
  void encode_backward(const EncodeParams& p, const View& in, const View& grad_out, const View& grad_in) override {
    need(in, size_t(p.n) * p.dims, "encode_backward in");
    need(grad_out, p.span(), "encode_backward grad_out");
    need(grad_in, size_t(p.n) * p.dims, "encode_backward grad_in");
    timed("encode_backward", [&] { cpu_ref::encode_backward(p, ptr(in), ptr(grad_out), ptr(grad_in)); });
  }
  void admm_tv(const AdmmTvParams& p, const View& x, const View& u, const View& eta) override {
    const size_t n = size_t(p.planes) * p.ny * p.nx;
    need(x, size_t(p.planes) * p.ny * p.stride, "admm_tv x");
    need(u, 2 * n, "admm_tv u");
    need(eta, 2 * n, "admm_tv eta");
    timed("admm_tv", [&] { cpu_ref::admm_tv(p, ptr(x), ptr(u), ptr(eta)); });
  }
  void admm_v(const AdmmVParams& p, const View& mx, const View& y, const View& xi, const View& v) override {
    const size_t n = size_t(p.planes) * p.ny * p.nx;
    need(mx, size_t(p.planes) * p.ny * p.stride, "admm_v mx");
    need(y, size_t(p.planes) * p.h * p.w, "admm_v y");
    need(xi, n, "admm_v xi");
    need(v, n, "admm_v v");
    timed("admm_v", [&] { cpu_ref::admm_v(p, ptr(mx), ptr(y), ptr(xi), ptr(v)); });
  }
  void admm_r(const AdmmRParams& p, const View& x, const View& u, const View& eta, const View& wr) override {
    const size_t n = size_t(p.planes) * p.ny * p.nx;
    need(x, size_t(p.planes) * p.ny * p.stride, "admm_r x");
    need(u, 2 * n, "admm_r u");
    need(eta, 2 * n, "admm_r eta");
    need(wr, 2 * n, "admm_r wr");
    timed("admm_r", [&] { cpu_ref::admm_r(p, ptr(x), ptr(u), ptr(eta), ptr(wr)); });
  }
  void admm_xspec(const AdmmXspecParams& p, const View& a, const View& b, const View& h, const View& rdiv) override {
    need(a, 2 * p.planes * p.plane_complex(), "admm_xspec a");
    need(b, 2 * p.planes * p.plane_complex(), "admm_xspec b");
    need(h, 2 * p.kernel_planes * p.plane_complex(), "admm_xspec h");
    need(rdiv, p.kernel_planes * p.plane_complex(), "admm_xspec rdiv");
    timed("admm_xspec", [&] { cpu_ref::admm_xspec(p, ptr(a), ptr(b), ptr(h), ptr(rdiv)); });
  }
  std::unique_ptr<FftPlan> make_fft(const FftShape& s) override {
    return std::make_unique<CpuFft>(*this, s);
  }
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
  static size_t rows(uint32_t n, uint32_t stride, uint32_t width) { return n ? size_t(n - 1) * stride + width : 0; }
  // The same contract as the Vulkan shaders', whose tiles live in shared memory.
  static void fused_fits(const MlpFusedParams& p, const char* op) {
    if (!p.fits()) bad_input(std::string(op) + ": needs depth >= 1 and layers 1 to " + std::to_string(kMlpFusedMaxWidth) + " wide");
  }
  static void need(const View& v, size_t n, const char* what) {
    if (v.count < n)
      bad_input(std::string("cpu backend: ") + what + " view holds " + std::to_string(v.count) +
                " floats, op needs " + std::to_string(n));
  }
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
