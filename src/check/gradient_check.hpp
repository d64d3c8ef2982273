#pragma once
// Backward kernels against central finite differences of their forward kernels, on a backend:
// for a random cotangent g, the backward kernel's dL/dp of L = <g, forward(p)> is compared
// with a fourth-order central difference of L (summed in double) at exact float steps. The
// error is normwise, max_i |analytic - numeric| / max_i |numeric|; the tolerance covers the
// difference's truncation and the forward's float rounding (estimates beside each case).
#include <string>
#include <vector>

#include "backend/backend.hpp"

namespace stinr {

struct GradientResult {
  std::string op, variant, backend;
  double error = 0, tolerance = 0;
  bool pass = false;
};

std::vector<GradientResult> gradient_checks(Backend& be, uint64_t seed);

}  // namespace stinr
