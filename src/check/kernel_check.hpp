#pragma once
// The kernel check: every op runs on the backend under test and on the CPU reference with
// the same seeded inputs; outputs are checked for guard-zone writes, then NaN/Inf, then
// compared. Exact ops must match bit for bit (max_ulp 0); bounded ops state their bound.
// One registry (kernel_cases()) lists every case, so a new kernel is checked the day it is
// added, on every backend (the model is ggml's test-backend-ops).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "backend/backend.hpp"

namespace stinr {

enum class Parity { Exact, Bounded };

// In: filled, not compared (an op may use it as scratch). Out: prefilled with a NaN marker,
// compared. InOut: filled and compared.
enum class Role { In, Out, InOut };

struct BufSpec {
  size_t count;
  Role role;
  // Fills an In/InOut buffer from the case's seeded RNG stream; null -> uniform [-1, 1).
  using Fill = std::function<void(std::vector<float>&, uint64_t seed)>;
  Fill fill;
};

struct KernelCase {
  std::string name;     // the op: shaders/<name>.comp and cpu_ref::<name>
  std::string variant;  // its parameters, printed on failure
  Parity parity = Parity::Exact;
  double bound = 0;           // max normwise relative error for Bounded cases
  std::string bound_reason;   // why the op is not exact
  std::vector<BufSpec> buffers;
  // Runs the op on `be`; views[i] addresses buffers[i] (inside guard zones).
  std::function<void(Backend& be, const std::vector<View>& views)> run;
  // FFT plans take views at offset 0, so their buffers get a trailing guard zone only.
  bool offset_zero = false;
  // An Exact op built on division, sqrt, fma or a transcendental: exact on the reference devices
  // (the CPU and lavapipe, which round them correctly), Bounded by device_bound elsewhere, where
  // Vulkan allows a few ULP (kDeviceArithmetic). 0: exact on every device (additions and
  // multiplications in a fixed order under `precise`).
  double device_bound = 0;
};

// Why device_bound exists, for the reports.
inline constexpr const char* kDeviceArithmetic =
    "division, sqrt and fma: Vulkan allows 2.5 ULP for x / y, about 4.5 ULP for sqrt (inherited from "
    "1 / inversesqrt) and a separately rounded product in fma; lavapipe and the CPU round them correctly";

// True where every op must be bit-exact against cpu_ref: the CPU backend and lavapipe (llvmpipe,
// the CI reference). A GPU driver may round division and sqrt differently.
bool reference_arithmetic(BackendKind kind, const std::string& device_name);
// The parity a case is held to on a device, and its bound (0 for Exact).
Parity parity_on(const KernelCase& c, BackendKind kind, const std::string& device_name);
double bound_on(const KernelCase& c, BackendKind kind, const std::string& device_name);

struct KernelResult {
  std::string name, variant;
  Parity parity = Parity::Exact;  // as held on the device under test (parity_on)
  double bound = 0;
  uint64_t max_ulp = 0;
  double max_rel_err = 0;
  bool pass = false;
  std::string message;  // what failed, "" when pass
};

std::vector<KernelCase> kernel_cases();

// Runs one case on `test` and `ref` (normally the CPU backend) with inputs from `seed`.
KernelResult check_kernel(const KernelCase& c, Backend& test, Backend& ref, uint64_t seed);

// ULP distance between two finite floats: 0 iff bit-identical (+0 and -0 are 1 apart).
uint64_t ulp_distance(float a, float b);

}  // namespace stinr
