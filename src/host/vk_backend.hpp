#pragma once
// The Vulkan backend. Ops record into one command buffer per batch of work; the batch is
// submitted when the host needs data back (download, sync), when it holds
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

class VulkanBuffer final : public Buffer {
 public:
  VulkanBuffer(size_t n) : Buffer(n) {}
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;  // non-null when the memory is host visible and coherent
  VkDevice device = VK_NULL_HANDLE;
  const std::atomic<bool>* lost = nullptr;  // the Context's: a lost device's memory is never freed
  ~VulkanBuffer() override;
};

class Pipelines;

class VulkanBackend final : public Backend {
 public:
  explicit VulkanBackend(const VulkanOptions& opts);
  ~VulkanBackend() override;

  BackendKind kind() const override { return BackendKind::Vulkan; }
  std::string device_name() const override { return ctx_->props.deviceName; }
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

 protected:
  void do_pad(const PadParams& p, const View& src, const View& dst) override;
  void do_crop(const CropParams& p, const View& src, const View& dst) override;
  void do_cmul(const CmulParams& p, const View& spec, const View& kernel) override;
  void do_axpby(const AxpbyParams& p, const View& x, const View& y) override;
  void do_fgp_primal(const FgpPrimalParams& p, const View& b, const View& dual, const View& x) override;
  void do_fgp_dual(const FgpDualParams& p, const View& dual_in, const View& x, const View& dual_out) override;
  void do_mlp_forward(const MlpParams& p, const View& in, const View& weights, const View& out) override;
  void do_mlp_fused_forward(const MlpFusedParams& p, const View& in, const View& weights, const View& acts) override;
  void do_mlp_fused_backward(const MlpFusedParams& p, const View& weights, const View& acts, const View& deltas,
                             const View& din) override;
  void do_mlp_backward_data(const MlpParams& p, const View& dout, const View& weights, const View& in,
                            const View& din) override;
  void do_mlp_backward_weights(const MlpGradParams& p, const View& dout, const View& in, const View& grad) override;
  void do_inr_output(const InrOutputParams& p, const View& z, const View& img) override;
  void do_inr_output_backward(const InrOutputParams& p, const View& z, const View& dimg, const View& dz) override;
  void do_adam(const AdamParams& p, const View& grad, const View& param, const View& m, const View& v) override;
  void do_encode(const EncodeParams& p, const View& in, const View& out) override;
  void do_encode_backward(const EncodeParams& p, const View& in, const View& grad_out, const View& grad_in) override;
  void do_admm_tv(const AdmmTvParams& p, const View& x, const View& u, const View& eta) override;
  void do_admm_v(const AdmmVParams& p, const View& mx, const View& y, const View& xi, const View& v) override;
  void do_admm_r(const AdmmRParams& p, const View& x, const View& u, const View& eta, const View& wr) override;
  void do_admm_xspec(const AdmmXspecParams& p, const View& a, const View& b, const View& h, const View& rdiv) override;

 private:
  // 1-D ops (ny == 0): `nx` invocations of a local_size 256 shader, flattened over a 2-D
  // grid of workgroups. 3-D ops: an nx x ny x nz grid of a local_size (64, 4, 1) shader.
  void dispatch(const char* op, std::initializer_list<View> views, const void* params, uint32_t params_size,
                uint64_t nx, uint32_t ny = 0, uint32_t nz = 1);
  VkCommandBuffer begin();
  void after_work(const char* name);
  void submit_and_wait();
  void check_alive() const;
  uint32_t max_dispatches_per_batch() const;
  void staging_copy(VulkanBuffer& b, size_t offset_bytes, size_t bytes, void* host, bool to_device);

  std::unique_ptr<Context> ctx_;
  std::unique_ptr<Pipelines> pipelines_;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkDescriptorPool descriptors_ = VK_NULL_HANDLE;
  VkQueryPool queries_ = VK_NULL_HANDLE;
  bool recording_ = false;
  uint32_t sets_used_ = 0, queries_used_ = 0;
  std::string last_op_;                   // the last op recorded, for the timeout message
  std::vector<std::string> query_names_;  // query i+1 ends the work named query_names_[i]
  std::map<std::string, OpTiming> timings_;
  std::unique_ptr<VulkanBuffer> staging_;
};

}  // namespace stinr::vk
