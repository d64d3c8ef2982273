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

// Under --device auto, a Slurm task's own GPU: Slurm lists the GPUs it gave the task by their
// index on the node (SLURM_STEP_GPUS, else SLURM_JOB_GPUS: "2" or "1,3"). Where the node shows
// the task every GPU (no cgroup device constraint: more GPUs than listed), auto takes the
// discrete or integrated device at the position of the first listed index among them, in
// enumeration order (assumed to be the node's PCI order, as Slurm's); where it shows only the
// task's own, auto's usual choice is already one of them (-1). Also -1 for a list that is not
// indices, past the devices, or naming a device stinr cannot use.
int slurm_gpu_index(const std::vector<DeviceInfo>& devices, const std::string& listed);

OpenedBackend open_backend(const BackendRequest& req);

// Devices as `stinr info` reports them; `why` says why there are none (no loader, ...).
std::vector<DeviceInfo> list_vulkan_devices(const std::string& device_spec, std::string* why);

// Validation-layer errors a Vulkan backend has reported (0 for the CPU backend).
long validation_errors(Backend& be);

}  // namespace stinr
