#include "host/vk_backend.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "host/pipelines.hpp"
#include "host/vk_check.hpp"

namespace stinr::vk {
namespace {

constexpr uint32_t kSetsPerBatch = 1024;
constexpr uint32_t kQueriesPerBatch = 2048;

// How long one batch may take before the device counts as hung: STINR_VK_TIMEOUT_S seconds
// (default 600).
double batch_timeout_s() {
  const char* e = std::getenv("STINR_VK_TIMEOUT_S");
  if (e && *e) {
    char* end = nullptr;
    const double v = std::strtod(e, &end);
    if (end && *end == 0 && v > 0 && v < 1e7) return v;
    throw Error(ErrorKind::BadInput, std::string("STINR_VK_TIMEOUT_S='") + e + "': expected seconds, > 0");
  }
  return 600;
}

// STINR_VK_GRAD_CHUNKS caps the chunks of one pass of the chunked weight gradients (vk_ops.cpp;
// a test sets it low to cross many passes; the bits do not depend on it).
uint32_t grad_chunks_cap() {
  const char* e = std::getenv("STINR_VK_GRAD_CHUNKS");
  if (e && *e) {
    char* end = nullptr;
    const long v = std::strtol(e, &end, 10);
    if (end && *end == 0 && v >= 1 && v <= 65535) return uint32_t(v);
    throw Error(ErrorKind::BadInput, std::string("STINR_VK_GRAD_CHUNKS='") + e + "': expected a count of chunks, 1 to 65535");
  }
  return 65535;
}

// Push constants of every shader start with this header (shaders/common/stinr.glsl): the
// element offset of each bound view inside its aligned binding, and the invocation count.
struct PushHeader {
  uint32_t base[4];
  uint32_t total;
};


}  // namespace

VulkanBackend::VulkanBackend(const VulkanOptions& opts)
    : ctx_(std::make_unique<Context>(opts)), timeout_s_(batch_timeout_s()), grad_chunks_cap_(grad_chunks_cap()) {
  VkDevice dev = ctx_->device;
  pipelines_ = std::make_unique<Pipelines>(dev, ctx_->float_modes);
  VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pi.queueFamilyIndex = ctx_->queue_family;
  VK_CHECK(vkCreateCommandPool(dev, &pi, nullptr, &pool_));
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = pool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(dev, &ai, &cmd_));
  VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VK_CHECK(vkCreateFence(dev, &fi, nullptr, &fence_));
  VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSetsPerBatch * 4};
  VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dp.maxSets = kSetsPerBatch;
  dp.poolSizeCount = 1;
  dp.pPoolSizes = &ps;
  VK_CHECK(vkCreateDescriptorPool(dev, &dp, nullptr, &descriptors_));
  if (ctx_->timestamps) {
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = kQueriesPerBatch;
    VK_CHECK(vkCreateQueryPool(dev, &qi, nullptr, &queries_));
  }
}

VulkanBackend::~VulkanBackend() {
  closing_ = true;
  if (ctx_->lost.load()) {  // see VulkanBuffer::~VulkanBuffer: nothing is destroyed
    (void)ctx_.release();
    (void)pipelines_.release();
    (void)staging_.release();
    (void)scratch_.release();
    return;
  }
  VkDevice dev = ctx_->device;
  if (dev) vkDeviceWaitIdle(dev);
  staging_.reset();
  scratch_.reset();
  pipelines_.reset();
  if (queries_) vkDestroyQueryPool(dev, queries_, nullptr);
  if (descriptors_) vkDestroyDescriptorPool(dev, descriptors_, nullptr);
  if (fence_) vkDestroyFence(dev, fence_, nullptr);
  if (pool_) vkDestroyCommandPool(dev, pool_, nullptr);
}

void VulkanBackend::check_alive() const {
  if (ctx_->lost.load())
    throw Error(ErrorKind::DeviceFailure, "the Vulkan device was lost earlier in this run; nothing more can run on it");
}

// lavapipe (a CPU device) runs a paper-preset INR step for about 100 s: 1024 dispatches in one
// batch would exceed any sane timeout, so a CPU device submits every 32 dispatches; on a GPU a
// submit costs more than the work between small batches, so it takes up to 1024.
uint32_t VulkanBackend::max_dispatches_per_batch() const {
  return ctx_->props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ? 32 : kSetsPerBatch;
}

VkCommandBuffer VulkanBackend::begin() {
  if (recording_) return cmd_;
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
  recording_ = true;
  ++batch_;
  query_names_.clear();
  queries_used_ = 0;
  if (queries_) {
    vkCmdResetQueryPool(cmd_, queries_, 0, kQueriesPerBatch);
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 0);
    queries_used_ = 1;
  }
  return cmd_;
}

void VulkanBackend::after_work(const char* name) {
  // Ops carry no dependency tracking: any op may read what the previous one wrote, so every
  // dispatch is followed by a full compute->compute (and ->host, for downloads) barrier.
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT |
                     VK_ACCESS_TRANSFER_READ_BIT;
  vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       0, 1, &mb, 0, nullptr, 0, nullptr);
  if (queries_) {
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, queries_used_++);
    query_names_.push_back(name);
  } else {
    timings_[name].count++;
  }
}

void VulkanBackend::dispatch(const char* op, std::initializer_list<View> views, const void* params,
                             uint32_t params_size, Grid g) {
  check_alive();
  const uint64_t nx = g.nx;
  const uint32_t ny = g.ny, nz = g.nz, variant = g.variant;
  const uint64_t invocations = ny ? nx * ny * nz : nx;
  if (invocations == 0) return;
  if (invocations > UINT32_MAX) throw Error(ErrorKind::OutOfResources, std::string(op) + ": too many elements for one dispatch");
  const auto& maxg = ctx_->props.limits.maxComputeWorkGroupCount;
  uint32_t gx, gy, gz = 1;
  if (ny == 0) {
    // More than 65535 workgroups need a second grid dimension (the shader flattens it).
    const uint64_t groups = (invocations + kLocalSize - 1) / kLocalSize;
    gx = uint32_t(std::min<uint64_t>(groups, std::min<uint32_t>(65535, maxg[0])));
    gy = uint32_t((groups + gx - 1) / gx);
  } else {
    gx = uint32_t((nx + kLocal2dX - 1) / kLocal2dX);
    gy = (ny + kLocal2dY - 1) / kLocal2dY;
    gz = nz;
  }
  if (gx > maxg[0] || gy > maxg[1] || gz > maxg[2])
    throw Error(ErrorKind::OutOfResources, std::string(op) + ": grid of " + std::to_string(gx) + "x" + std::to_string(gy) +
                                               "x" + std::to_string(gz) + " workgroups exceeds the device's limits");
  if (sets_used_ >= max_dispatches_per_batch() || queries_used_ + 1 >= kQueriesPerBatch) sync();
  const Pipeline& p = pipelines_->get(op, uint32_t(views.size()), variant);
  VkCommandBuffer c = begin();
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = descriptors_;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &p.set_layout;
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(ctx_->device, &ai, &set));
  sets_used_++;

  // Bind each view from an offset aligned down to the device's requirement; the shader adds
  // the remainder (base[i]). The range runs to the end of the allocation, so a shader that
  // writes past its view lands in the caller's guard zone, where the kernel check sees it.
  PushHeader hdr{};
  const VkDeviceSize align = std::max<VkDeviceSize>(4, ctx_->props.limits.minStorageBufferOffsetAlignment);
  VkDescriptorBufferInfo infos[4];
  VkWriteDescriptorSet writes[4];
  uint32_t i = 0;
  for (const View& v : views) {
    const VkDeviceSize bytes = VkDeviceSize(v.offset) * 4, aligned = bytes / align * align;
    infos[i] = {as_vulkan(v)->buffer, aligned, VK_WHOLE_SIZE};
    recorded(*as_vulkan(v));
    hdr.base[i] = uint32_t((bytes - aligned) / 4);
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[i].pBufferInfo = &infos[i];
    ++i;
  }
  vkUpdateDescriptorSets(ctx_->device, i, writes, 0, nullptr);
  hdr.total = uint32_t(invocations);
  uint8_t push[kMaxPushBytes] = {};
  std::memcpy(push, &hdr, sizeof hdr);
  std::memcpy(push + sizeof hdr, params, params_size);

  vkCmdBindPipeline(c, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
  vkCmdBindDescriptorSets(c, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &set, 0, nullptr);
  vkCmdPushConstants(c, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, kMaxPushBytes, push);
  vkCmdDispatch(c, gx, gy, gz);
  last_op_ = op;
  after_work(op);
}

void VulkanBackend::record_external(const char* name, const std::function<void(VkCommandBuffer)>& rec) {
  check_alive();
  if (queries_used_ + 1 >= kQueriesPerBatch) sync();
  rec(begin());
  last_op_ = name;
  after_work(name);
}

void VulkanBackend::submit_and_wait() {
  if (!recording_) return;
  VK_CHECK(vkEndCommandBuffer(cmd_));
  recording_ = false;
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd_;
  VK_CHECK(vkQueueSubmit(ctx_->queue, 1, &si, fence_));
  // A bounded wait: a device that stops answering is reported, not waited on forever.
  const VkResult w = vkWaitForFences(ctx_->device, 1, &fence_, VK_TRUE, uint64_t(timeout_s_ * 1e9));
  if (w == VK_TIMEOUT || w == VK_ERROR_DEVICE_LOST) {
    ctx_->lost = true;
    char msg[640];
    std::snprintf(msg, sizeof msg,
                  "the Vulkan device (%s) %s a batch of %u dispatches (the last: %s)%s; run on the CPU backend "
                  "(--device cpu), downsample, or raise STINR_VK_TIMEOUT_S",
                  ctx_->props.deviceName, w == VK_TIMEOUT ? "did not finish" : "was lost running", sets_used_,
                  last_op_, w == VK_TIMEOUT ? (" within " + std::to_string(timeout_s_) + " s").c_str() : "");
    throw Error(ErrorKind::DeviceFailure, msg);
  }
  VK_CHECK(w);
  VK_CHECK(vkResetFences(ctx_->device, 1, &fence_));
  if (queries_ && queries_used_ > 1) {
    std::vector<uint64_t> ts(queries_used_);
    VK_CHECK(vkGetQueryPoolResults(ctx_->device, queries_, 0, queries_used_, ts.size() * 8, ts.data(), 8,
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    const double ms_per_tick = double(ctx_->props.limits.timestampPeriod) * 1e-6;
    for (size_t q = 0; q + 1 < ts.size(); ++q) {
      auto& t = timings_[query_names_[q]];
      t.count++;
      t.total_ms += double(ts[q + 1] - ts[q]) * ms_per_tick;
    }
  }
  VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VK_CHECK(vkResetDescriptorPool(ctx_->device, descriptors_, 0));
  sets_used_ = 0;
  queries_used_ = 0;
}

void VulkanBackend::sync() {
  check_alive();
  submit_and_wait();
}

}  // namespace stinr::vk
