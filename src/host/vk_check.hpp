#pragma once
// VK_CHECK(call): throws stinr::Error naming the call, its VkResult and file:line.
// Out-of-memory results map to ErrorKind::OutOfResources, everything else to DeviceFailure.
#include <vulkan/vulkan.h>

#include <string>

#include "core/error.hpp"

namespace stinr::vk {

const char* result_name(VkResult r);
[[noreturn]] void fail(VkResult r, const char* call, const char* file, int line);

}  // namespace stinr::vk

#define VK_CHECK(call)                                                      \
  do {                                                                      \
    const VkResult vk_check_r_ = (call);                                    \
    if (vk_check_r_ != VK_SUCCESS) ::stinr::vk::fail(vk_check_r_, #call, __FILE__, __LINE__); \
  } while (0)
