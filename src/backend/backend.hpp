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

// The buffers of an op as the backends take them: views (the op list's In and Out,
// ops/op_params.hpp, are pointers in cpu_ref).
using In = const View&;
using Out = const View&;

// The view checks of every op (backend_checks.cpp): each view lies inside its buffer and holds
// at least what the op's parameters make it read or write.
#define STINR_DECLARE_CHECK(name, P, decl, args, ...) void check_##name(const P& p, STINR_UNPAREN decl);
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
#define STINR_PUBLIC_OP(name, P, decl, args, ...) \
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
#define STINR_DECLARE_IMPL(name, P, decl, args, ...) virtual void do_##name(const P& p, STINR_UNPAREN decl) = 0;
  STINR_BACKEND_OPS(STINR_DECLARE_IMPL)
#undef STINR_DECLARE_IMPL
};

}  // namespace stinr
