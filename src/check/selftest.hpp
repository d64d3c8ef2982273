#pragma once
// The whole self test as data: kernel parity (when the backend under test is not the CPU
// reference itself), the adjoint check of every operator, and operator parity between
// backends. Returns the JSON `stinr selftest --json` prints; no I/O.
#include <cstdint>
#include <functional>
#include <string>

#include "backend/backend.hpp"
#include "core/json.hpp"

namespace stinr {

struct SelftestOptions {
  uint64_t seed = 1;
  std::string filter;  // run only kernels/operators whose name contains this
  bool large = true;   // include the 1024x768 operator cases
  std::function<void(const std::string&)> progress;  // one line per case, or null
};

struct SelftestReport {
  Json json;
  bool pass = false;
  int failures = 0;
};

SelftestReport run_selftest(Backend& test, Backend& ref, const SelftestOptions& opt);

}  // namespace stinr
