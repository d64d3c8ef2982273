#include "host/context.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "host/float_controls.hpp"
#include "host/vk_check.hpp"

namespace stinr::vk {
namespace {

const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool has_layer(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  for (auto& l : layers)
    if (std::strcmp(l.layerName, name) == 0) return true;
  return false;
}

const char* type_name(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

int type_rank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

int compute_family(VkPhysicalDevice pd) {
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
  std::vector<VkQueueFamilyProperties> fam(n);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, fam.data());
  int best = -1;
  for (uint32_t i = 0; i < n; ++i) {
    if (!(fam[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
    // A compute-only family is usually the async compute engine; otherwise take the first.
    if (best < 0 || !(fam[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) best = int(i);
  }
  return best;
}


// Why this device cannot run stinr ("" if it can).
std::string rejection(VkPhysicalDevice pd, const VkPhysicalDeviceProperties& p) {
  if (p.apiVersion < VK_API_VERSION_1_1) return "Vulkan 1.1 required, device has " +
      std::to_string(VK_VERSION_MAJOR(p.apiVersion)) + "." + std::to_string(VK_VERSION_MINOR(p.apiVersion));
  if (compute_family(pd) < 0) return "no compute queue";
  if (p.limits.maxComputeWorkGroupInvocations < 256) return "fewer than 256 invocations per workgroup";
  if (p.limits.maxPushConstantsSize < 128) return "fewer than 128 bytes of push constants";
  return "";
}

struct Instance {
  VkInstance handle = VK_NULL_HANDLE;
  bool validation = false;
};

Instance make_instance(bool want_validation) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "stinr";
  app.apiVersion = VK_API_VERSION_1_1;
  std::vector<const char*> layers, exts;
  Instance inst;
  if (want_validation && has_layer(kValidationLayer)) {
    layers.push_back(kValidationLayer);
    exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    inst.validation = true;
  }
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  ci.enabledLayerCount = uint32_t(layers.size());
  ci.ppEnabledLayerNames = layers.data();
  ci.enabledExtensionCount = uint32_t(exts.size());
  ci.ppEnabledExtensionNames = exts.data();
  const VkResult r = vkCreateInstance(&ci, nullptr, &inst.handle);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw Error(ErrorKind::DeviceFailure,
                "the Vulkan loader found no driver (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER); install "
                "mesa-vulkan-drivers or a GPU driver, or check VK_DRIVER_FILES / VK_ICD_FILENAMES");
  VK_CHECK(r);
  return inst;
}

// Fills `out` with every device and picks one; returns its index in `pds` or -1.
int choose(VkInstance inst, const VulkanOptions& opts, std::vector<VkPhysicalDevice>& pds,
           std::vector<DeviceInfo>& out) {
  uint32_t n = 0;
  VK_CHECK(vkEnumeratePhysicalDevices(inst, &n, nullptr));
  pds.resize(n);
  if (n) VK_CHECK(vkEnumeratePhysicalDevices(inst, &n, pds.data()));
  out.clear();
  const std::string want = opts.device == "auto" ? "" : opts.device;
  const bool by_index = !want.empty() && std::all_of(want.begin(), want.end(), ::isdigit);
  int best = -1, best_rank = -1;
  for (uint32_t i = 0; i < n; ++i) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(pds[i], &p);
    DeviceInfo d;
    d.index = int(i);
    d.name = p.deviceName;
    d.type = type_name(p.deviceType);
    d.rejected_because = rejection(pds[i], p);
    if (d.rejected_because.empty()) choose_float_modes(pds[i], &d.float_controls);
    if (d.rejected_because.empty() && !want.empty()) {
      const bool match = by_index ? std::stoi(want) == int(i) : d.name.find(want) != std::string::npos;
      if (!match) d.rejected_because = "not the requested device '" + want + "'";
    }
    if (d.rejected_because.empty() && type_rank(p.deviceType) > best_rank) {
      best = int(i);
      best_rank = type_rank(p.deviceType);
    }
    out.push_back(d);
  }
  for (auto& d : out)
    if (d.rejected_because.empty() && d.index != best) d.rejected_because = "a better device was found";
  if (best >= 0) out[size_t(best)].selected = true;
  return best;
}

}  // namespace

std::vector<DeviceInfo> Context::enumerate(const VulkanOptions& opts) {
  Instance inst = make_instance(false);
  std::vector<VkPhysicalDevice> pds;
  std::vector<DeviceInfo> out;
  try {
    choose(inst.handle, opts, pds, out);
  } catch (...) {
    vkDestroyInstance(inst.handle, nullptr);
    throw;
  }
  vkDestroyInstance(inst.handle, nullptr);
  return out;
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT sev,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* user) {
  if (sev >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    static_cast<Context*>(user)->validation_errors_++;
    std::fprintf(stderr, "stinr: Vulkan validation error: %s\n", data->pMessage);
  } else if (sev >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    std::fprintf(stderr, "stinr: Vulkan validation warning: %s\n", data->pMessage);
  }
  return VK_FALSE;
}

Context::Context(const VulkanOptions& opts) {
  Instance inst = make_instance(opts.validation);
  instance = inst.handle;
  try {
    if (inst.validation) {
      VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
      mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
      mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
      mi.pfnUserCallback = &Context::on_message;
      mi.pUserData = this;
      auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
      if (create) VK_CHECK(create(instance, &mi, nullptr, &messenger_));
    }
    std::vector<VkPhysicalDevice> pds;
    const int best = choose(instance, opts, pds, devices);
    if (best < 0) {
      std::string msg = opts.device.empty() ? "no usable Vulkan device"
                                            : "--device " + opts.device + ": no usable Vulkan device of that index or name";
      if (devices.empty()) msg += " (the loader found none: is a driver such as mesa-vulkan-drivers installed?)";
      bool asked_for_missing = false;
      for (auto& d : devices) {
        msg += "\n  [" + std::to_string(d.index) + "] " + d.name + " (" + d.type + "): " + d.rejected_because;
        asked_for_missing = asked_for_missing || d.rejected_because.rfind("not the requested device", 0) == 0;
      }
      // Naming a device that is not there is a usage error; having none usable is the device's.
      throw Error(asked_for_missing ? ErrorKind::BadInput : ErrorKind::DeviceFailure, msg);
    }
    physical = pds[size_t(best)];
    vkGetPhysicalDeviceProperties(physical, &props);
    vkGetPhysicalDeviceMemoryProperties(physical, &mem_props);
    queue_family = uint32_t(compute_family(physical));
    {
      uint32_t n = 0;
      vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, nullptr);
      std::vector<VkQueueFamilyProperties> fam(n);
      vkGetPhysicalDeviceQueueFamilyProperties(physical, &n, fam.data());
      timestamps = fam[queue_family].timestampValidBits > 0 && props.limits.timestampPeriod > 0;
    }
    const float priority = 1.f;
    VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    qi.queueFamilyIndex = queue_family;
    qi.queueCount = 1;
    qi.pQueuePriorities = &priority;
    VkPhysicalDeviceFeatures supported{}, features{};
    vkGetPhysicalDeviceFeatures(physical, &supported);
    // Out-of-bounds accesses are silent heap corruption on lavapipe (buffers are host
    // memory); tests turn robust access on so they fail loudly and early instead.
    features.robustBufferAccess = opts.robust && supported.robustBufferAccess;
    float_modes = choose_float_modes(physical);
    std::vector<const char*> exts;
    if (float_modes.any()) exts.push_back(VK_KHR_SHADER_FLOAT_CONTROLS_EXTENSION_NAME);
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    di.enabledExtensionCount = uint32_t(exts.size());
    di.ppEnabledExtensionNames = exts.data();
    di.queueCreateInfoCount = 1;
    di.pQueueCreateInfos = &qi;
    di.pEnabledFeatures = &features;
    VK_CHECK(vkCreateDevice(physical, &di, nullptr, &device));
    vkGetDeviceQueue(device, queue_family, 0, &queue);
  } catch (...) {
    release();
    throw;
  }
}

Context::~Context() { release(); }

void Context::release() {
  if (device) vkDestroyDevice(device, nullptr);
  device = VK_NULL_HANDLE;
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance, messenger_, nullptr);
    messenger_ = VK_NULL_HANDLE;
  }
  if (instance) vkDestroyInstance(instance, nullptr);
  instance = VK_NULL_HANDLE;
}

}  // namespace stinr::vk
