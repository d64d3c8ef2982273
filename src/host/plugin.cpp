// Entry points of libstinr_vulkan.so. stinr loads this module at run time (src/backend/
// select.cpp), so a machine without a Vulkan loader still runs stinr on the CPU backend.
#include "backend/plugin_api.hpp"
#include "host/context.hpp"
#include "host/vk_backend.hpp"

namespace {

std::vector<stinr::DeviceInfo> enumerate(const stinr::VulkanOptions& o) { return stinr::vk::Context::enumerate(o); }

stinr::Backend* create(const stinr::VulkanOptions& o, std::vector<stinr::DeviceInfo>* devices) {
  auto* be = new stinr::vk::VulkanBackend(o);
  if (devices) *devices = be->context().devices;
  return be;
}

long validation_errors(stinr::Backend* be) {
  auto* vb = dynamic_cast<stinr::vk::VulkanBackend*>(be);
  return vb ? vb->context().validation_errors() : 0;
}

const stinr::VulkanPluginApi api = {stinr::kVulkanPluginVersion, &enumerate, &create, &validation_errors};

}  // namespace

extern "C" __attribute__((visibility("default"))) const stinr::VulkanPluginApi* stinr_vulkan_plugin() { return &api; }
