#pragma once
// Generic operator checks, run on every operator and backend (after ODL's diagnostics):
//  - adjoint: the normalised error |<Ax, y> - <x, A^T y>| / (||A|| ||x|| ||y||), worst over
//    several seeded random pairs; ||A|| by power iteration on A^T A. A wrong adjoint gives
//    O(1); a correct one float rounding (~1e-7).
//  - parity: apply and adjoint on the backend under test against the CPU backend.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "recon/operator.hpp"

namespace stinr {

struct AdjointResult {
  std::string op, backend, variant;
  double error = 0, norm = 0, tolerance = 0;
  bool pass = false;
};

AdjointResult adjoint_check(LinearOperator& op, uint64_t seed, int trials = 4, double tol = 1e-6);

struct ParityResult {
  std::string op, backend, variant;
  double max_rel_err = 0, bound = 0;
  bool pass = false;
};

// Builds the same operator on both backends via make(be) and compares outputs for one
// seeded input: normwise relative error max|a - b| / max|b| for apply and adjoint.
ParityResult operator_parity(const std::function<std::unique_ptr<LinearOperator>(Backend&)>& make,
                             Backend& test, Backend& ref, uint64_t seed, double bound);

}  // namespace stinr
