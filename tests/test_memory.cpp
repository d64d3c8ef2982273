// The Vulkan backend's choice of memory (src/host/memory_choice.hpp) on made-up devices: the
// rule needs no GPU to check, and no GPU has run stinr yet.
#include <doctest/doctest.h>

#include "host/memory_choice.hpp"

using namespace stinr::vk;

namespace {

constexpr VkMemoryPropertyFlags kLocal = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
constexpr VkMemoryPropertyFlags kHost = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;

struct Device {
  VkPhysicalDeviceMemoryProperties mp{};
  void heap(VkDeviceSize bytes) { mp.memoryHeaps[mp.memoryHeapCount++].size = bytes; }
  void type(VkMemoryPropertyFlags f, uint32_t heap) {
    mp.memoryTypes[mp.memoryTypeCount].propertyFlags = f;
    mp.memoryTypes[mp.memoryTypeCount++].heapIndex = heap;
  }
};

constexpr VkDeviceSize GiB = VkDeviceSize(1) << 30, MiB = VkDeviceSize(1) << 20;

}  // namespace

TEST_CASE("memory: a discrete GPU without resizable BAR gets device memory and staging, not its 256 MiB window") {
  Device d;  // as an NVIDIA driver reports one: VRAM, system RAM, the BAR window
  d.heap(80 * GiB), d.heap(64 * GiB), d.heap(256 * MiB);
  d.type(kLocal, 0), d.type(kHost, 1), d.type(kHost | VK_MEMORY_PROPERTY_HOST_CACHED_BIT, 1), d.type(kLocal | kHost, 2);
  const MemoryChoice c = choose_memory(d.mp, 0xF);
  CHECK(c.type == 0);
  CHECK_FALSE(c.mappable);
}

TEST_CASE("memory: resizable BAR, an integrated GPU and lavapipe map their device memory directly") {
  Device rebar;  // the whole of VRAM mappable
  rebar.heap(24 * GiB), rebar.heap(64 * GiB);
  rebar.type(kLocal, 0), rebar.type(kHost, 1), rebar.type(kLocal | kHost, 0);
  CHECK(choose_memory(rebar.mp, 0x7).type == 2);
  CHECK(choose_memory(rebar.mp, 0x7).mappable);
  Device uma;  // one heap, every type device-local and mappable (lavapipe, integrated GPUs)
  uma.heap(16 * GiB);
  uma.type(kLocal | kHost | VK_MEMORY_PROPERTY_HOST_CACHED_BIT, 0);
  CHECK(choose_memory(uma.mp, 0x1).type == 0);
  CHECK(choose_memory(uma.mp, 0x1).mappable);
}

TEST_CASE("memory: the buffer's allowed types are respected, host memory is the last resort") {
  Device d;
  d.heap(8 * GiB), d.heap(32 * GiB);
  d.type(kLocal, 0), d.type(kHost, 1);
  CHECK(choose_memory(d.mp, 0x3).type == 0);
  const MemoryChoice host_only = choose_memory(d.mp, 0x2);  // the buffer may not live in type 0
  CHECK(host_only.type == 1);
  CHECK(host_only.mappable);
  CHECK(choose_memory(d.mp, 0x0).type == UINT32_MAX);
}
