#pragma once
// The kernel check's cases, a file per family of ops (ggml's test-backend-ops registers a case
// per op the same way): each add_<family>_cases appends its ops' cases at small, awkward and
// realistic sizes. kernel_cases() (kernel_cases.cpp) lists the families.
#include <string>
#include <vector>

#include "check/kernel_check.hpp"
#include "core/format.hpp"
#include "core/rng.hpp"
#include "cpu_ref/half.hpp"

namespace stinr::cases {

void add_basic_cases(std::vector<KernelCase>& cases);    // pad, crop, cmul, axpby, fma_peak, vmul, pack_half, sum_partials
void add_tv_cases(std::vector<KernelCase>& cases);       // fgp_*, admm_*, tv_grad, motion_tv_grad
void add_encoding_cases(std::vector<KernelCase>& cases); // encode*, hash_*
void add_mlp_cases(std::vector<KernelCase>& cases);      // mlp_*, inr_output*, adam
void add_udn_cases(std::vector<KernelCase>& cases);      // conv2d*, leaky_relu*, batch_norm*, upsample2x*
void add_fft_cases(std::vector<KernelCase>& cases);      // the FFT plans (VkFFT against our Stockham FFT)

// Helpers the families share.

// The bound of an op built on division and sqrt on a device that rounds them within Vulkan's
// allowance (kDeviceArithmetic): a chain of at most a division, a sqrt and a few exact
// multiplications, about 8 ULP of its result (4.8e-7 relative), with room.
constexpr double kDeviceBound = 1e-6;

// Packed halves of uniform [lo, hi) values: what a half tensor holds (op_params.hpp).
inline auto halves(float lo, float hi) {
  return [lo, hi](std::vector<float>& d, uint64_t seed) {
    Rng rng(seed);
    for (auto& x : d) {
      const float a = rng.uniform(lo, hi);
      x = cpu_ref::pack2(a, rng.uniform(lo, hi));
    }
  };
}

inline std::string dims(std::initializer_list<long> v) {
  std::string s;
  for (long x : v) {
    if (!s.empty()) s += 'x';
    s += std::to_string(x);
  }
  return s;
}

inline std::string dims_of_encoding(const EncodeParams& p, float range) {
  return std::to_string(p.n) + " points x " + std::to_string(p.dims) + " dims, " + std::to_string(p.levels) +
         " levels, |p| <= " + num(range) + (p.stride ? ", stride " + std::to_string(p.stride) : "") +
         (p.alpha < float(p.levels) ? ", alpha " + num(p.alpha) : "");
}

// Random real data in the packed FFT layout inside the data window, zero outside it.
inline void fill_fft_real(const FftShape& s, std::vector<float>& v, uint64_t seed) {
  Rng rng(seed);
  for (size_t r = 0; r < size_t(s.batches) * s.ny; ++r)
    for (int x = 0; x < s.row_stride(); ++x)
      v[r * s.row_stride() + x] = (x < s.window_w() && int(r % size_t(s.ny)) < s.window_h()) ? rng.uniform(-1.f, 1.f) : 0.f;
}

inline const char* kFftReason =
    "VkFFT and the CPU Stockham FFT use different radix orders and twiddle tables; float rounding differs and grows "
    "like log2(n) * 2^-24 relative to the largest value";
constexpr double kFftBound = 2e-5;


}  // namespace stinr::cases
