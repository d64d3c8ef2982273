#pragma once
// Compute pipelines built from the SPIR-V embedded at build time (cmake/StinrShaders.cmake),
// one per shaders/<op>.comp, created on first use, with the device's float modes requested
// (host/float_controls.hpp), one per variant: a variant is the value of the shader's
// specialisation constant 0 (the MLP ops' fp16 flags), folded by the driver when it compiles
// the pipeline, so the fp32 pipeline carries no fp16 code. Every op binds only storage buffers
// (bindings 0..n-1) and one push-constant block of at most kMaxPushBytes.
#include <vulkan/vulkan.h>

#include <map>
#include <string>

#include "host/float_controls.hpp"
#include "ops/op_params.hpp"  // the shaders' local sizes

namespace stinr::vk {

constexpr uint32_t kMaxPushBytes = 128;

struct Pipeline {
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
  uint32_t bindings = 0;
};

class Pipelines {
 public:
  Pipelines(VkDevice device, FloatModes modes);
  ~Pipelines();
  const Pipeline& get(const std::string& op, uint32_t bindings, uint32_t variant = 0);

 private:
  VkDevice device_;
  FloatModes modes_;
  VkPipelineCache cache_ = VK_NULL_HANDLE;
  std::map<std::pair<std::string, uint32_t>, Pipeline> pipelines_;  // by (op, variant)
};

}  // namespace stinr::vk
