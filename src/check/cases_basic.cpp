// Kernel-check cases: The elementwise and copy ops: pad, crop, cmul, axpby, fma_peak, vmul, pack_half, sum_partials.
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "check/kernel_cases.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cases {

void add_basic_cases(std::vector<KernelCase>& cases) {
  for (auto [planes, sh, sw, dh, ds] : {std::array<uint32_t, 5>{1, 1, 1, 2, 4}, {2, 33, 17, 66, 36},
                                        {3, 75, 100, 150, 202}}) {
    const PadParams p{planes, sh, sw, dh, ds};
    cases.push_back({"pad", dims({planes, sh, sw}) + " -> " + dims({dh, ds}), Parity::Exact, 0, "",
                     {{size_t(planes) * sh * sw, Role::In, {}}, {size_t(planes) * dh * ds, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& v) { be.pad(p, v[0], v[1]); }});
    const CropParams c{planes, sh, sw, dh, ds};
    cases.push_back({"crop", dims({planes, dh, ds}) + " -> " + dims({sh, sw}), Parity::Exact, 0, "",
                     {{size_t(planes) * dh * ds, Role::In, {}}, {size_t(planes) * sh * sw, Role::Out, {}}},
                     [c](Backend& be, const std::vector<View>& v) { be.crop(c, v[0], v[1]); }});
  }

  for (auto [planes, kplanes, row, rows] : {std::array<uint32_t, 4>{1, 1, 1, 1}, {6, 3, 101, 150}, {2, 1, 4099, 1},
                                            {1, 1, 1025, 1536}})
    for (uint32_t conj : {0u, 1u}) {
      const CmulParams p{planes, kplanes, row, rows, conj};
      const size_t n = p.plane_complex();
      cases.push_back({"cmul", dims({planes, rows, row}) + " by " + dims({kplanes, rows, row}) + (conj ? " conj" : ""),
                       Parity::Exact, 0, "",
                       {{2 * planes * n, Role::InOut, {}}, {2 * kplanes * n, Role::In, {}}},
                       [p](Backend& be, const std::vector<View>& v) { be.cmul(p, v[0], v[1]); }});
    }

  for (uint32_t n : {1u, 1000u, 100003u}) {
    const AxpbyParams p{n, 0.7f, -1.3f};
    cases.push_back({"axpby", "n=" + std::to_string(n) + " a=0.7 b=-1.3", Parity::Exact, 0, "",
                     {{n, Role::In, {}}, {n, Role::InOut, {}}},
                     [p](Backend& be, const std::vector<View>& v) { be.axpby(p, v[0], v[1]); }});
  }

  // The FMA microkernel: a tail of fewer than 16 elements, one and 37 steps of each chain.
  for (auto [n, iters] : {std::array<uint32_t, 2>{1, 1}, {1000, 37}, {100003, 5}}) {
    const FmaPeakParams p{n, iters};
    cases.push_back({"fma_peak", "n=" + std::to_string(n) + " iters=" + std::to_string(iters), Parity::Bounded, 1e-5,
                     "fma is one rounding on the CPU, but Vulkan lets it round the product on its own and lavapipe "
                     "does (measured: up to 11 ULP after 37 chained steps); a benchmark kernel, not in any result",
                     {{n, Role::In, {}}, {n, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& v) { be.fma_peak(p, v[0], v[1]); }});
  }

  for (uint32_t n : {1u, 1000u, 100003u}) {
    const VmulParams p{n};
    cases.push_back({"vmul", "n=" + std::to_string(n), Parity::Exact, 0, "",
                     {{n, Role::In, {}}, {n, Role::InOut, {}}},
                     [p](Backend& be, const std::vector<View>& v) { be.vmul(p, v[0], v[1]); }});
  }
  // Saturation, ties, subnormal halves, signed zeros and odd counts through pack_half.
  for (uint32_t n : {1u, 2u, 1001u, 65537u}) {
    auto extremes = [](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      const float special[] = {0.f, -0.f, 65504.f, 65519.f, 65520.f, 1e9f, -1e9f, 6.1e-5f, 5.96e-8f, 2.98e-8f, 1e-10f,
                               -3e-6f, 1.f + 1.f / 2048.f, 1.f + 3.f / 2048.f, 2049.f, 2051.f, 1.1754944e-38f};
      for (size_t i = 0; i < d.size(); ++i) {
        const uint64_t r = rng.next();
        d[i] = r % 4 == 0 ? special[(r >> 8) % (sizeof special / sizeof *special)]
                          : std::ldexp(rng.uniform(-1.f, 1.f), int((r >> 16) % 48) - 30);
      }
    };
    const PackHalfParams p{n};
    cases.push_back({"pack_half", "n=" + std::to_string(n), Parity::Exact, 0, "", {{n, Role::In, extremes}, {p.words(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.pack_half(p, b[0], b[1]); }});
  }
  // The weight gradients' second pass: one part (a copy, or one sum), several, a long vector.
  for (auto [n, parts, acc] : {std::array<uint32_t, 3>{1, 1, 0}, {1, 1, 1}, {1000, 7, 0}, {1000, 7, 1}, {100003, 3, 1}}) {
    const SumPartialsParams p{n, parts, acc};
    cases.push_back({"sum_partials", "n=" + std::to_string(n) + " parts=" + std::to_string(parts) + (acc ? " accumulate" : ""),
                     Parity::Exact, 0, "", {{size_t(n) * parts, Role::In, {}}, {n, acc ? Role::InOut : Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.sum_partials(p, b[0], b[1]); }});
  }
}

}  // namespace stinr::cases
