#pragma once
// The SPIR-V edit that asks for fp32 float-control modes (SPV_KHR_float_controls): glslang
// cannot spell these modes in GLSL 450, and which ones a device allows is known only at run
// time (host/float_controls.hpp), so they are added to each embedded module when its pipeline
// is made: one OpCapability and one OpExecutionMode (width 32) per mode, and the
// SPV_KHR_float_controls extension (the modules are SPIR-V 1.3). No Vulkan calls: tested on its
// own (tests/test_spirv_modes.cpp, with spirv-val where installed).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace stinr::vk {

struct FloatModes {
  bool sz_inf_nan = false;       // SignedZeroInfNanPreserve, 32-bit
  bool denorm_preserve = false;  // DenormPreserve, 32-bit
  bool rte = false;              // RoundingModeRTE, 32-bit
  bool any() const { return sz_inf_nan || denorm_preserve || rte; }
};

// The module with `m` requested for each entry point (a copy; unchanged when !m.any()). Throws
// stinr::Error when `words` is not a well-formed SPIR-V module with an entry point.
std::vector<uint32_t> with_float_modes(const uint32_t* words, size_t count, FloatModes m);

}  // namespace stinr::vk
