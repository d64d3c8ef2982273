#pragma once
// Vulkan instance, physical-device selection and the logical device with one compute queue.
// Selection prefers discrete > integrated > virtual > CPU devices; VulkanOptions::device (or
// STINR_DEVICE, resolved by the caller) overrides it by index or name substring. When nothing
// fits, the error lists every device and why it was rejected.
#include <vulkan/vulkan.h>

#include <atomic>
#include <string>
#include <vector>

#include "backend/device_info.hpp"
#include "host/float_controls.hpp"

namespace stinr::vk {

class Context {
 public:
  explicit Context(const VulkanOptions& opts);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // Lists devices without creating a logical device (for `stinr info`).
  static std::vector<DeviceInfo> enumerate(const VulkanOptions& opts);

  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t queue_family = 0;
  VkPhysicalDeviceProperties props{};
  VkPhysicalDeviceMemoryProperties mem_props{};
  FloatModes float_modes;        // requested in every stinr shader (host/float_controls.hpp)
  bool timestamps = false;       // the queue family writes timestamps
  // Set when a batch did not finish in time (or the driver reported the device lost): work
  // may still be running and reading our memory, so from then on nothing is freed or
  // destroyed (the process is about to exit with code 4) and every new call throws.
  std::atomic<bool> lost{false};
  std::vector<DeviceInfo> devices;

  // Validation messages of severity error seen so far (0 without the layer).
  long validation_errors() const { return validation_errors_.load(); }

 private:
  void release();
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  std::atomic<long> validation_errors_{0};
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT*,
                                                   void*);
};

}  // namespace stinr::vk
