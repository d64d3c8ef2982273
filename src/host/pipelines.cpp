#include "host/pipelines.hpp"

#include <cstring>
#include <vector>

#include "host/vk_check.hpp"
#include "stinr_spirv.hpp"

namespace stinr::vk {

Pipelines::Pipelines(VkDevice device, FloatModes modes) : device_(device), modes_(modes) {
  VkPipelineCacheCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  VK_CHECK(vkCreatePipelineCache(device_, &ci, nullptr, &cache_));
}

Pipelines::~Pipelines() {
  for (auto& [name, p] : pipelines_) {
    vkDestroyPipeline(device_, p.pipeline, nullptr);
    vkDestroyPipelineLayout(device_, p.layout, nullptr);
    vkDestroyDescriptorSetLayout(device_, p.set_layout, nullptr);
  }
  vkDestroyPipelineCache(device_, cache_, nullptr);
}

const Pipeline& Pipelines::get(const std::string& op, uint32_t bindings, uint32_t variant) {
  auto it = pipelines_.find({op, variant});
  if (it != pipelines_.end()) {
    if (it->second.bindings != bindings)
      throw Error(ErrorKind::DeviceFailure, "pipeline '" + op + "' used with a different binding count");
    return it->second;
  }
  const spirv::Module* mod = nullptr;
  for (const auto& m : spirv::modules)
    if (op == m.name) mod = &m;
  if (!mod) throw Error(ErrorKind::DeviceFailure, "no SPIR-V module for op '" + op + "' (shaders/" + op + ".comp)");

  Pipeline p;
  p.bindings = bindings;
  std::vector<VkDescriptorSetLayoutBinding> b(bindings);
  for (uint32_t i = 0; i < bindings; ++i) {
    b[i].binding = i;
    b[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    b[i].descriptorCount = 1;
    b[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  VkDescriptorSetLayoutCreateInfo dl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dl.bindingCount = bindings;
  dl.pBindings = b.data();
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &dl, nullptr, &p.set_layout));
  VkPushConstantRange pcr{VK_SHADER_STAGE_COMPUTE_BIT, 0, kMaxPushBytes};
  VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pl.setLayoutCount = 1;
  pl.pSetLayouts = &p.set_layout;
  pl.pushConstantRangeCount = 1;
  pl.pPushConstantRanges = &pcr;
  VK_CHECK(vkCreatePipelineLayout(device_, &pl, nullptr, &p.layout));
  VkShaderModuleCreateInfo sm{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  const std::vector<uint32_t> code = with_float_modes(mod->words, mod->count, modes_);
  sm.codeSize = code.size() * sizeof(uint32_t);
  sm.pCode = code.data();
  VkShaderModule module;
  VK_CHECK(vkCreateShaderModule(device_, &sm, nullptr, &module));
  VkComputePipelineCreateInfo cp{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cp.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  cp.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  cp.stage.module = module;
  cp.stage.pName = "main";
  // Constant 0 is the variant (a module that declares no such constant ignores it).
  const VkSpecializationMapEntry entry{0, 0, sizeof(uint32_t)};
  const VkSpecializationInfo spec{1, &entry, sizeof variant, &variant};
  cp.stage.pSpecializationInfo = &spec;
  cp.layout = p.layout;
  const VkResult r = vkCreateComputePipelines(device_, cache_, 1, &cp, nullptr, &p.pipeline);
  vkDestroyShaderModule(device_, module, nullptr);
  VK_CHECK(r);
  return pipelines_.emplace(std::make_pair(op, variant), p).first->second;
}

}  // namespace stinr::vk
