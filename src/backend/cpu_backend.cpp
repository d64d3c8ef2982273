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

// f(floats of each view): the views as the cpu_ref functions take them.
template <class F, class... V>
void on_floats(F&& f, const V&... views) {
  f(ptr(views)...);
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

  // Every op is its cpu_ref twin on the views' floats, timed.
#define STINR_CPU_OP(name, P, decl, args, ...)                                                     \
  void do_##name(const P& p, STINR_UNPAREN decl) override {                                         \
    timed(#name, [&] { on_floats([&](auto*... f) { cpu_ref::name(p, f...); }, STINR_UNPAREN args); }); \
  }
  STINR_BACKEND_OPS(STINR_CPU_OP)
#undef STINR_CPU_OP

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
