#pragma once
// The table libstinr_vulkan.so exports (symbol stinr_vulkan_plugin). Both sides are built
// from this tree with one compiler, so C++ types and exceptions (stinr::Error) cross it.
#include <vector>

#include "backend/backend.hpp"
#include "backend/device_info.hpp"

namespace stinr {

constexpr int kVulkanPluginVersion = 3;  // 2: Backend::memory_bytes; 3: DeviceInfo::float_controls

struct VulkanPluginApi {
  int version;
  std::vector<DeviceInfo> (*enumerate)(const VulkanOptions&);
  Backend* (*create)(const VulkanOptions&, std::vector<DeviceInfo>* devices);
  long (*validation_errors)(Backend*);
};

}  // namespace stinr

extern "C" const stinr::VulkanPluginApi* stinr_vulkan_plugin();
