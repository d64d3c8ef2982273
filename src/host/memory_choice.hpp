#pragma once
// Which memory type a storage buffer goes in (header-only, so the tests can check the rule on
// made-up devices without a GPU).
//   1. Device-local memory the host can map, when its heap is the device's main memory (at
//      least half the largest device-local heap): lavapipe, integrated GPUs, discrete GPUs with
//      resizable BAR. No staging copies.
//   2. Otherwise device-local memory, with transfers through a staging buffer: a discrete GPU
//      without resizable BAR, whose mappable device-local heap is a window of about 256 MiB
//      that the paper preset's activations alone would overflow.
//   3. Otherwise any host-visible coherent memory.
#include <vulkan/vulkan.h>

#include <cstdint>

namespace stinr::vk {

struct MemoryChoice {
  uint32_t type = UINT32_MAX;  // UINT32_MAX: none fits
  bool mappable = false;
};

inline uint32_t find_memory(const VkPhysicalDeviceMemoryProperties& mp, uint32_t bits, VkMemoryPropertyFlags want,
                            VkDeviceSize min_heap = 0) {
  for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & want) == want &&
        mp.memoryHeaps[mp.memoryTypes[i].heapIndex].size >= min_heap)
      return i;
  return UINT32_MAX;
}

inline MemoryChoice choose_memory(const VkPhysicalDeviceMemoryProperties& mp, uint32_t bits) {
  const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  VkDeviceSize largest = 0;
  for (uint32_t i = 0; i < mp.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) {
      const VkDeviceSize h = mp.memoryHeaps[mp.memoryTypes[i].heapIndex].size;
      largest = h > largest ? h : largest;
    }
  MemoryChoice c;
  c.type = find_memory(mp, bits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | host, largest / 2);
  if (c.type != UINT32_MAX) return c.mappable = true, c;
  c.type = find_memory(mp, bits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (c.type != UINT32_MAX) return c;
  c.type = find_memory(mp, bits, host);
  c.mappable = c.type != UINT32_MAX;
  return c;
}

}  // namespace stinr::vk
