#pragma once
// Float controls (VK_KHR_shader_float_controls, core in Vulkan 1.2): which fp32 modes stinr
// asks its shaders to run under (added to each module by host/spirv_modes.hpp). What is asked
// for, where the device allows it:
//  - SignedZeroInfNanPreserve: no fast-math folding of signed zeros, infinities or NaN (the
//    kernels' ReLU masks and the non-finite checks rely on IEEE behaviour);
//  - DenormPreserve: denormal inputs and results kept, as the CPU reference keeps them;
//  - RoundingModeRTE: round to nearest even, the CPU's mode.
// VkFFT's shaders are compiled by VkFFT and run under the device's defaults.
#include <vulkan/vulkan.h>

#include <string>

#include "host/spirv_modes.hpp"

namespace stinr::vk {

// The modes to request on this device: those it supports for fp32, none without the extension.
// `described` (optional) receives the same in words, for `stinr info`.
FloatModes choose_float_modes(VkPhysicalDevice pd, std::string* described = nullptr);

}  // namespace stinr::vk
