#include "host/float_controls.hpp"

#include <cstring>

namespace stinr::vk {

namespace {
bool has_extension(VkPhysicalDevice pd, const char* name) {
  uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> ext(n);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, ext.data());
  for (auto& e : ext)
    if (std::strcmp(e.extensionName, name) == 0) return true;
  return false;
}

}  // namespace

FloatModes choose_float_modes(VkPhysicalDevice pd, std::string* described) {
  FloatModes m;
  if (!has_extension(pd, VK_KHR_SHADER_FLOAT_CONTROLS_EXTENSION_NAME)) {
    if (described) *described = "not offered (no VK_KHR_shader_float_controls); stinr's shaders run under the device's defaults";
    return m;
  }
  VkPhysicalDeviceFloatControlsProperties fc{};
  fc.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FLOAT_CONTROLS_PROPERTIES;
  VkPhysicalDeviceProperties2 p2{};
  p2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  p2.pNext = &fc;
  vkGetPhysicalDeviceProperties2(pd, &p2);
  m.sz_inf_nan = fc.shaderSignedZeroInfNanPreserveFloat32;
  // Where denormal or rounding modes cannot be set for 32 bits alone, a request for fp32 would
  // have to be repeated for every width a shader uses: stinr asks only where fp32 stands alone.
  m.denorm_preserve = fc.shaderDenormPreserveFloat32 &&
                      fc.denormBehaviorIndependence != VK_SHADER_FLOAT_CONTROLS_INDEPENDENCE_NONE;
  m.rte = fc.shaderRoundingModeRTEFloat32 && fc.roundingModeIndependence != VK_SHADER_FLOAT_CONTROLS_INDEPENDENCE_NONE;
  if (described) {
    auto yn = [](bool b) { return b ? "yes" : "no"; };
    std::string s = std::string("fp32 modes stinr's shaders ask for, where the device has them: keep signed zeros and "
                                "non-finite values ") + yn(m.sz_inf_nan) + ", preserve denormals " +
                    yn(m.denorm_preserve) + ", round to nearest even " + yn(m.rte);
    if (!m.any()) s += " (none: the device's defaults)";
    *described = s;
  }
  return m;
}

}  // namespace stinr::vk
