// The Vulkan backend's memory: buffers (allocation, zero fill, their release after the work that
// names them), the memory it reports for the budget, and host transfers (mapped, or through a
// staging buffer).
#include <algorithm>
#include <cstring>

#include "core/format.hpp"
#include "core/memory.hpp"
#include "host/memory_choice.hpp"
#include "host/vk_backend.hpp"
#include "host/vk_check.hpp"

namespace stinr::vk {

VulkanBuffer::~VulkanBuffer() {
  if (owner) owner->finish_work_on(*this);
  // Work of a lost device may still read this memory: leak it rather than free it under a
  // running shader (seen: SIGSEGV inside llvmpipe's code when a batch timed out).
  if (lost && lost->load()) return;
  if (mapped) vkUnmapMemory(device, memory);
  if (buffer) vkDestroyBuffer(device, buffer, nullptr);
  if (memory) vkFreeMemory(device, memory, nullptr);
}

void VulkanBackend::finish_work_on(const VulkanBuffer& b) noexcept {
  if (closing_ || !recording_ || b.batch != batch_ || ctx_->lost.load()) return;
  try {
    submit_and_wait();
  } catch (...) {
    // The device was lost (Context::lost is set): the buffer is leaked, not freed.
  }
}

// The largest device-local heap (alloc's first choice of memory); on a CPU or integrated
// device that heap is the machine's memory, so no more than what is available now.
uint64_t VulkanBackend::memory_bytes() const {
  const auto& mp = ctx_->mem_props;
  uint64_t heap = 0;
  for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
    if (mp.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)
      heap = std::max<uint64_t>(heap, mp.memoryHeaps[mp.memoryTypes[i].heapIndex].size);
  const auto type = ctx_->props.deviceType;
  if (type == VK_PHYSICAL_DEVICE_TYPE_CPU || type == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU) {
    const uint64_t host = available_host_memory_bytes();
    if (host > 0) heap = heap > 0 ? std::min(heap, host) : host;
  }
  return heap;
}

BufferPtr VulkanBackend::alloc(size_t n) {
  check_alive();
  const VkDeviceSize bytes = std::max<VkDeviceSize>(4, VkDeviceSize(n) * 4);
  if (bytes > ctx_->props.limits.maxStorageBufferRange)
    throw Error(ErrorKind::OutOfResources,
                "buffer of " + num(double(bytes) / (1 << 20), 5) + " MiB exceeds the device's storage buffer range of " +
                    num(double(ctx_->props.limits.maxStorageBufferRange) / (1 << 20), 5) +
                    " MiB: reconstruct fewer frames at once (--window) or downsample");
  auto b = std::make_unique<VulkanBuffer>(n);
  b->device = ctx_->device;
  b->lost = &ctx_->lost;
  b->owner = this;
  VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bi.size = bytes;
  bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VK_CHECK(vkCreateBuffer(ctx_->device, &bi, nullptr, &b->buffer));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx_->device, b->buffer, &req);
  // The memory type by host/memory_choice.hpp's rule: mappable device-local memory where it is
  // the device's main memory, else device-local memory with a staging buffer for transfers.
  const MemoryChoice choice = choose_memory(ctx_->mem_props, req.memoryTypeBits);
  const uint32_t type = choice.type;
  const bool mappable = choice.mappable;
  if (type == UINT32_MAX) throw Error(ErrorKind::DeviceFailure, "no memory type for a storage buffer");
  VkMemoryAllocateInfo mi{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mi.allocationSize = req.size;
  mi.memoryTypeIndex = type;
  VK_CHECK(vkAllocateMemory(ctx_->device, &mi, nullptr, &b->memory));
  VK_CHECK(vkBindBufferMemory(ctx_->device, b->buffer, b->memory, 0));
  if (mappable) VK_CHECK(vkMapMemory(ctx_->device, b->memory, 0, VK_WHOLE_SIZE, 0, &b->mapped));
  // New buffers hold zeros, as on the CPU backend: an op that reads a buffer nobody wrote
  // (0 * y in axpby, say) then gives the same bits on every run instead of whatever the
  // memory held (measured: the INR's same-seed test failed on lavapipe without this).
  if (b->mapped) {
    std::memset(b->mapped, 0, bytes);
  } else {
    VkBuffer vb = b->buffer;
    VulkanBuffer* filled = b.get();
    record_external("fill", [this, vb, filled](VkCommandBuffer c) {
      recorded(*filled);
      vkCmdFillBuffer(c, vb, 0, VK_WHOLE_SIZE, 0);
      VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};  // a transfer write, seen by later shaders
      mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
      mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT;
      vkCmdPipelineBarrier(c, VK_PIPELINE_STAGE_TRANSFER_BIT,
                           VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &mb, 0, nullptr,
                           0, nullptr);
    });
  }
  return b;
}

void VulkanBackend::staging_copy(VulkanBuffer& b, size_t off, size_t bytes, void* host, bool to_device) {
  if (!staging_ || staging_->size() * 4 < bytes) {
    staging_.reset();
    VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    auto s = std::make_unique<VulkanBuffer>((bytes + 3) / 4);
    s->device = ctx_->device;
    s->lost = &ctx_->lost;
    bi.size = bytes;
    bi.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    VK_CHECK(vkCreateBuffer(ctx_->device, &bi, nullptr, &s->buffer));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx_->device, s->buffer, &req);
    VkMemoryAllocateInfo mi{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    mi.allocationSize = req.size;
    mi.memoryTypeIndex = find_memory(ctx_->mem_props, req.memoryTypeBits,
                                     VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    VK_CHECK(vkAllocateMemory(ctx_->device, &mi, nullptr, &s->memory));
    VK_CHECK(vkBindBufferMemory(ctx_->device, s->buffer, s->memory, 0));
    VK_CHECK(vkMapMemory(ctx_->device, s->memory, 0, VK_WHOLE_SIZE, 0, &s->mapped));
    staging_ = std::move(s);
  }
  if (to_device) std::memcpy(staging_->mapped, host, bytes);
  VkCommandBuffer c = begin();
  VkBufferCopy region{to_device ? 0 : off, to_device ? off : 0, bytes};
  if (to_device)
    vkCmdCopyBuffer(c, staging_->buffer, b.buffer, 1, &region);
  else
    vkCmdCopyBuffer(c, b.buffer, staging_->buffer, 1, &region);
  // The copy must finish before later dispatches read (upload) or the host reads (download).
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(c, VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
  submit_and_wait();
  if (!to_device) std::memcpy(host, staging_->mapped, bytes);
}

void VulkanBackend::upload(const View& dst, const float* src) {
  auto* b = as_vulkan(dst);
  if (dst.offset + dst.count > b->size()) bad_input("vulkan upload: view out of range");
  // Work recorded earlier may still read this memory: finish it before overwriting.
  sync();
  if (b->mapped)
    std::memcpy(static_cast<float*>(b->mapped) + dst.offset, src, dst.count * 4);
  else
    staging_copy(*b, dst.offset * 4, dst.count * 4, const_cast<float*>(src), true);
}

void VulkanBackend::download(const View& src, float* dst) {
  auto* b = as_vulkan(src);
  if (src.offset + src.count > b->size()) bad_input("vulkan download: view out of range");
  sync();
  if (b->mapped)
    std::memcpy(dst, static_cast<const float*>(b->mapped) + src.offset, src.count * 4);
  else
    staging_copy(*b, src.offset * 4, src.count * 4, dst, false);
}

}  // namespace stinr::vk
