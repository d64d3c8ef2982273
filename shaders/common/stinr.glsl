// Shared by every shaders/<op>.comp.
// Push constants begin with STINR_HEADER (mirrors PushHeader in src/host/vk_backend.cpp):
//   base0..base3  element offset of binding i's view inside its (aligned) binding
//   total         number of invocations that do work
// then the op's own parameters (mirrors the *Params struct in src/ops/op_params.hpp, or in the
// family header it includes: admm_params.hpp, encoding_params.hpp, udn_params.hpp).
#define STINR_HEADER uint base0; uint base1; uint base2; uint base3; uint total;

// Flat invocation index over a 2-D grid of workgroups (dispatches above 65535 groups use y).
uint stinr_index() {
  return gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
}
