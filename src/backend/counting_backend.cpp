#include "backend/counting_backend.hpp"

#include <algorithm>
#include <cstring>

namespace stinr {
namespace {

template <class... V>
void unused(const V&...) {}

class Counter {
 public:
  void add(size_t n) { peak_ = std::max(peak_, live_ += n); }
  void remove(size_t n) { live_ -= n; }
  size_t live() const { return live_; }
  size_t peak() const { return peak_; }

 private:
  size_t live_ = 0, peak_ = 0;
};

class CountedBuffer final : public Buffer {
 public:
  CountedBuffer(size_t n, const std::shared_ptr<Counter>& c) : Buffer(n), counter_(c) { counter_->add(n); }
  ~CountedBuffer() override { counter_->remove(size()); }

 private:
  std::shared_ptr<Counter> counter_;  // shared: a buffer may outlive its backend
};

class NoFft final : public FftPlan {
 public:
  explicit NoFft(const FftShape& s) : s_(s) {}
  const FftShape& shape() const override { return s_; }
  void forward(const View&) override {}
  void inverse(const View&) override {}

 private:
  FftShape s_;
};

class Counting final : public CountingBackend {
 public:
  BackendKind kind() const override { return BackendKind::Cpu; }
  std::string device_name() const override { return "counting (runs nothing)"; }
  uint64_t memory_bytes() const override { return 0; }
  BufferPtr alloc(size_t n) override { return std::make_unique<CountedBuffer>(n, counter_); }
  void upload(const View&, const float*) override {}
  void download(const View& src, float* dst) override { std::memset(dst, 0, src.count * sizeof(float)); }
  void sync() override {}
  std::unique_ptr<FftPlan> make_fft(const FftShape& s) override { return std::make_unique<NoFft>(s); }
  std::map<std::string, OpTiming> timings() const override { return {}; }
  void reset_timings() override {}
  size_t live_floats() const override { return counter_->live(); }
  size_t peak_floats() const override { return counter_->peak(); }

 protected:
#define STINR_NO_OP(name, P, decl, args, ...) \
  void do_##name(const P&, STINR_UNPAREN decl) override { unused(STINR_UNPAREN args); }
  STINR_BACKEND_OPS(STINR_NO_OP)
#undef STINR_NO_OP

 private:
  std::shared_ptr<Counter> counter_ = std::make_shared<Counter>();
};

}  // namespace

std::unique_ptr<CountingBackend> make_counting_backend() { return std::make_unique<Counting>(); }

}  // namespace stinr
