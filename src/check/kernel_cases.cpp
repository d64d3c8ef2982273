// The registry of kernel-check cases: every op at small, awkward and realistic sizes, a file
// per family (cases_<family>.cpp). A new op adds its cases to its family's file.
#include "check/kernel_cases.hpp"

namespace stinr {

std::vector<KernelCase> kernel_cases() {
  std::vector<KernelCase> cases;
  cases::add_basic_cases(cases);
  cases::add_tv_cases(cases);
  cases::add_encoding_cases(cases);
  cases::add_mlp_cases(cases);
  cases::add_udn_cases(cases);
  cases::add_fft_cases(cases);
  return cases;
}

}  // namespace stinr
