#pragma once
// Picks and opens a backend. Device spec (from --device, else STINR_DEVICE, else "auto"):
//   auto      the best Vulkan device, else the CPU backend (said once on stderr)
//   cpu       the CPU backend
//   vulkan    the best Vulkan device, or an error listing every device and why it was rejected
//   N | NAME  the Vulkan device with that index, or whose name contains NAME
#include <memory>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "backend/device_info.hpp"

namespace stinr {

struct BackendRequest {
  std::string device;       // "" -> STINR_DEVICE -> "auto"
  bool validation = false;  // also on when STINR_VALIDATION=1
  bool robust = false;      // also on when STINR_VALIDATION=1
};

struct OpenedBackend {
  std::unique_ptr<Backend> backend;
  std::vector<DeviceInfo> devices;  // every Vulkan device seen (empty without Vulkan)
  std::string fallback_reason;      // why auto fell back to the CPU ("" otherwise)
};

OpenedBackend open_backend(const BackendRequest& req);

// Devices as `stinr info` reports them; `why` says why there are none (no loader, ...).
std::vector<DeviceInfo> list_vulkan_devices(const std::string& device_spec, std::string* why);

// Validation-layer errors a Vulkan backend has reported (0 for the CPU backend).
long validation_errors(Backend& be);

}  // namespace stinr
