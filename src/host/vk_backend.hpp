#pragma once
// The Vulkan backend (vk_backend.cpp: recording and submission; vk_memory.cpp: buffers and
// transfers; vk_ops.cpp: the ops' bodies). Ops record into one command buffer per batch of
// work; the batch is submitted when the host needs data back (download, sync), when it holds
// max_dispatches_per_batch() dispatches, or when a per-batch pool runs out. Each wait is
// bounded (STINR_VK_TIMEOUT_S, default 600 s): a batch that does not finish marks the device
// lost (Context::lost) and throws DeviceFailure; nothing is freed after that.
// Each dispatch is followed by a timestamp, so timings() reports device time per op.
#include <vulkan/vulkan.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "host/context.hpp"

namespace stinr::vk {

class VulkanBackend;

class VulkanBuffer final : public Buffer {
 public:
  VulkanBuffer(size_t n) : Buffer(n) {}
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;  // non-null when the memory is host visible and coherent
  VkDevice device = VK_NULL_HANDLE;
  const std::atomic<bool>* lost = nullptr;  // the Context's: a lost device's memory is never freed
  // The backend that made it and the batch that last recorded work on it: a buffer freed while
  // that batch is unsubmitted (an op that threw after earlier ones were recorded, say) first
  // runs the batch, so no submitted command names freed memory.
  VulkanBackend* owner = nullptr;
  uint64_t batch = 0;
  ~VulkanBuffer() override;
};
// The Vulkan buffer under a view (every buffer of a VulkanBackend is one).
inline VulkanBuffer* as_vulkan(const View& v) { return static_cast<VulkanBuffer*>(v.buf); }

class Pipelines;

class VulkanBackend final : public Backend {
 public:
  explicit VulkanBackend(const VulkanOptions& opts);
  ~VulkanBackend() override;

  BackendKind kind() const override { return BackendKind::Vulkan; }
  std::string device_name() const override { return ctx_->props.deviceName; }
  uint64_t memory_bytes() const override;
  BufferPtr alloc(size_t n) override;
  void upload(const View& dst, const float* src) override;
  void download(const View& src, float* dst) override;
  void sync() override;

  std::unique_ptr<FftPlan> make_fft(const FftShape& s) override;

  std::map<std::string, OpTiming> timings() const override { return timings_; }
  void reset_timings() override { timings_.clear(); }

  Context& context() { return *ctx_; }
  VkCommandPool command_pool() const { return pool_; }
  VkFence fence() const { return fence_; }
  // Records work that is not one of our shaders (VkFFT) into the current batch, followed by
  // the same barrier and timestamp as a dispatch.
  void record_external(const char* name, const std::function<void(VkCommandBuffer)>& rec);
  // Marks b as used by the batch being recorded (dispatch does it for its views).
  void recorded(VulkanBuffer& b) const { b.batch = batch_; }
  // Called by a buffer being freed: runs the current batch when it recorded work on b.
  void finish_work_on(const VulkanBuffer& b) noexcept;

 protected:
#define STINR_VK_IMPL(name, P, decl, args, ...) void do_##name(const P& p, STINR_UNPAREN decl) override;
  STINR_BACKEND_OPS(STINR_VK_IMPL)
#undef STINR_VK_IMPL

 private:
  // 1-D ops (ny == 0): `nx` invocations of a local_size 256 shader, flattened over a 2-D
  // grid of workgroups. 3-D ops: an nx x ny x nz grid of a local_size (64, 4, 1) shader.
  // variant: the pipeline's specialisation constant 0 (Pipelines).
  void dispatch(const char* op, std::initializer_list<View> views, const void* params, uint32_t params_size, Grid g);
  VkCommandBuffer begin();
  void after_work(const char* name);
  void submit_and_wait();
  void check_alive() const;
  uint32_t max_dispatches_per_batch() const;
  void staging_copy(VulkanBuffer& b, size_t offset_bytes, size_t bytes, void* host, bool to_device);
  // A view of n floats of the backend's own scratch buffer (the weight gradients' partials),
  // grown on demand.
  View scratch(size_t n);
  // A weight gradient of `floats` values summed over `chunks` chunks of points: pass1(c0, nc,
  // out, stride, accumulate) records the partials of chunks c0.. c0 + nc - 1 into out, chunk k's
  // at (k - c0) * stride (or, for a lone chunk, straight into grad, stride 0); the partials are
  // then added into grad in chunk order. At most max_per_pass chunks a pass.
  using GradPass = std::function<void(uint32_t c0, uint32_t nc, const View& out, uint32_t stride, bool accumulate)>;
  void chunked_gradient(uint32_t chunks, size_t floats, uint32_t max_per_pass, const View& grad, bool accumulate,
                        const GradPass& pass1);

  std::unique_ptr<Context> ctx_;
  std::unique_ptr<Pipelines> pipelines_;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkDescriptorPool descriptors_ = VK_NULL_HANDLE;
  VkQueryPool queries_ = VK_NULL_HANDLE;
  bool recording_ = false;
  bool closing_ = false;  // in the destructor: buffers freed now need no batch run
  uint64_t batch_ = 0;    // counts batches begun: VulkanBuffer::batch
  uint32_t sets_used_ = 0, queries_used_ = 0;
  const char* last_op_ = "";  // the last op recorded (a name with static storage), for the timeout message
  double timeout_s_;          // STINR_VK_TIMEOUT_S, read once
  std::vector<std::string> query_names_;  // query i+1 ends the work named query_names_[i]
  std::map<std::string, OpTiming> timings_;
  std::unique_ptr<VulkanBuffer> staging_;
  BufferPtr scratch_;
  uint32_t grad_chunks_cap_;  // STINR_VK_GRAD_CHUNKS, read once
};

}  // namespace stinr::vk
