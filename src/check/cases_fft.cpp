// Kernel-check cases: The FFT plans: VkFFT (or any backend's plan) against the CPU Stockham FFT.
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "check/kernel_cases.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cases {

void add_fft_cases(std::vector<KernelCase>& cases) {
  // FFT sizes: the 1x1 image's 2x2 grid, awkward mixed-radix sizes (75x100 -> 150x200, 3
  // channels), and 1024x768's 2048x1536. A size with a factor of 17 is refused by the plan.
  // The last two have a data window, as the forward model uses them: zero input outside it,
  // inverse compared inside it.
  for (FftShape s : {FftShape{2, 2, 1}, FftShape{200, 150, 3}, FftShape{36, 64, 2}, FftShape{2048, 1536, 1},
                     FftShape{40, 30, 2, 15, 20}, FftShape{2048, 1536, 1, 768, 1024}, FftShape{200, 150, 2, 75, 100},
                     FftShape{200, 150, 1, 75, 100}, FftShape{64, 48, 1, 24, 32}}) {
    std::string v = dims({s.batches, s.ny, s.nx});
    if (s.data_h) v += " window " + dims({s.data_h, s.data_w});
    const uint32_t rows = uint32_t(s.window_h()), cols = uint32_t(s.window_w());
    cases.push_back({"fft2_r2c", v, Parity::Bounded, kFftBound, kFftReason,
                     {{s.floats(), Role::InOut, [s](std::vector<float>& d, uint64_t seed) { fill_fft_real(s, d, seed); }}},
                     [s](Backend& be, const std::vector<View>& v) { be.make_fft(s)->forward(v[0]); }, true});
    // c2r input: the half spectrum of random real data (a valid Hermitian spectrum); output
    // compared on the nx real columns only, since padding columns are unspecified.
    const CropParams crop{uint32_t(s.batches), rows, cols, uint32_t(s.ny), uint32_t(s.row_stride())};
    cases.push_back({"fft2_c2r", v, Parity::Bounded, kFftBound, kFftReason,
                     {{s.floats(), Role::In,
                       [s](std::vector<float>& d, uint64_t seed) {
                         fill_fft_real(s, d, seed);
                         cpu_ref::fft2_r2c(s, d.data());
                       }},
                      {size_t(s.batches) * rows * cols, Role::Out, {}}},
                     [s, crop](Backend& be, const std::vector<View>& v) {
                       be.make_fft(s)->inverse(v[0]);
                       be.crop(crop, v[0], v[1]);
                     }, true});
  }
}

}  // namespace stinr::cases
