#pragma once
// What device selection saw: every device, whether it was chosen, and why not. Shared by the
// Vulkan plugin (which fills it) and `stinr info` (which prints it).
#include <string>
#include <vector>

namespace stinr {

struct DeviceInfo {
  int index = -1;
  std::string name;
  std::string type;  // "discrete", "integrated", "virtual", "cpu", "other"
  bool selected = false;
  std::string rejected_because;  // empty when usable
  std::string float_controls;    // the fp32 float-control modes stinr requests there, in words
};

struct VulkanOptions {
  std::string device;       // "" / "auto": best by type; else an index or a name substring
  bool validation = false;  // enable VK_LAYER_KHRONOS_validation when present
  bool robust = false;      // enable robustBufferAccess
};

}  // namespace stinr
