// The registry of kernel-check cases: every op at small, awkward and realistic sizes.
#include <cmath>
#include <cstring>
#include <string>

#include "check/kernel_check.hpp"
#include "core/format.hpp"
#include "core/rng.hpp"
#include "cpu_ref/half.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr {
namespace {

// The bound of an op built on division and sqrt on a device that rounds them within Vulkan's
// allowance (kDeviceArithmetic): a chain of at most a division, a sqrt and a few exact
// multiplications, about 8 ULP of its result (4.8e-7 relative), with room.
constexpr double kDeviceBound = 1e-6;

// Packed halves of uniform [lo, hi) values: what a half tensor holds (op_params.hpp).
auto halves(float lo, float hi) {
  return [lo, hi](std::vector<float>& d, uint64_t seed) {
    Rng rng(seed);
    for (auto& x : d) {
      const float a = rng.uniform(lo, hi);
      x = cpu_ref::pack2(a, rng.uniform(lo, hi));
    }
  };
}

std::string dims(std::initializer_list<long> v) {
  std::string s;
  for (long x : v) {
    if (!s.empty()) s += 'x';
    s += std::to_string(x);
  }
  return s;
}

std::string dims_of_encoding(const EncodeParams& p, float range) {
  return std::to_string(p.n) + " points x " + std::to_string(p.dims) + " dims, " + std::to_string(p.levels) +
         " levels, |p| <= " + num(range) + (p.stride ? ", stride " + std::to_string(p.stride) : "") +
         (p.alpha < float(p.levels) ? ", alpha " + num(p.alpha) : "");
}

// Random real data in the packed FFT layout inside the data window, zero outside it.
void fill_fft_real(const FftShape& s, std::vector<float>& v, uint64_t seed) {
  Rng rng(seed);
  for (size_t r = 0; r < size_t(s.batches) * s.ny; ++r)
    for (int x = 0; x < s.row_stride(); ++x)
      v[r * s.row_stride() + x] = (x < s.window_w() && int(r % size_t(s.ny)) < s.window_h()) ? rng.uniform(-1.f, 1.f) : 0.f;
}

const char* kFftReason =
    "VkFFT and the CPU Stockham FFT use different radix orders and twiddle tables; float rounding differs and grows "
    "like log2(n) * 2^-24 relative to the largest value";
constexpr double kFftBound = 2e-5;

}  // namespace

std::vector<KernelCase> kernel_cases() {
  std::vector<KernelCase> cases;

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

  // FGP halves at a 1x1 plane, awkward sizes and 3 planes; lambda and step of both signs of
  // magnitude, with and without non-negativity. Dual inputs of magnitude up to 2 exercise the
  // projection.
  for (auto [planes, h, w] : {std::array<uint32_t, 3>{1, 1, 1}, {1, 7, 5}, {3, 33, 47}, {2, 128, 96}}) {
    const size_t n = size_t(planes) * h * w;
    auto big = [](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      for (auto& v : d) v = rng.uniform(-2.f, 2.f);
    };
    for (uint32_t nonneg : {0u, 1u}) {
      const FgpPrimalParams p{planes, h, w, nonneg, 0.37f};
      cases.push_back({"fgp_primal", dims({planes, h, w}) + (nonneg ? " nonneg" : ""), Parity::Exact, 0, "",
                       {{n, Role::In, {}}, {2 * n, Role::In, big}, {n, Role::Out, {}}},
                       [p](Backend& be, const std::vector<View>& v) { be.fgp_primal(p, v[0], v[1], v[2]); }});
    }
    const FgpDualParams d{planes, h, w, 1.f / (8 * 0.37f)};
    cases.push_back({"fgp_dual", dims({planes, h, w}), Parity::Exact, 0, "",
                     {{2 * n, Role::In, big}, {n, Role::In, {}}, {2 * n, Role::Out, {}}},
                     [d](Backend& be, const std::vector<View>& v) { be.fgp_dual(d, v[0], v[1], v[2]); }});
    cases.back().device_bound = kDeviceBound;
    cases.push_back({"fgp_dual", dims({planes, h, w}) + " in place", Parity::Exact, 0, "",
                     {{2 * n, Role::InOut, big}, {n, Role::In, {}}},
                     [d](Backend& be, const std::vector<View>& v) { be.fgp_dual(d, v[0], v[1], v[0]); }});
    cases.back().device_bound = kDeviceBound;
  }

  // ADMM kernels on padded grids: a 2x2 grid (every neighbour wraps), awkward sizes with a
  // sensor window, and 3 planes at a realistic size; both w-updates; the tutorial's mu
  // magnitudes and O(1) ones (the latter make every term matter in the rounding).
  for (auto [planes, ny, nx, h, w] : {std::array<uint32_t, 5>{1, 2, 2, 1, 1}, {2, 12, 10, 6, 5},
                                      {1, 30, 36, 15, 18}, {3, 150, 200, 75, 100}}) {
    const uint32_t stride = 2 * (nx / 2 + 1);
    const size_t n = size_t(planes) * ny * nx, ns = size_t(planes) * ny * stride;
    const std::string v = dims({planes, ny, nx});
    for (auto [mu1, mu2, mu3, tau] : {std::array<float, 4>{1e-6f, 1e-5f, 4e-5f, 1e-4f}, {0.37f, 0.61f, 1.3f, 0.2f}}) {
      const std::string m = " mu " + num(mu2);
      const AdmmTvParams t{planes, ny, nx, stride, mu2, 1.f / mu2, tau / mu2};
      cases.push_back({"admm_tv", v + m, Parity::Exact, 0, "",
                       {{ns, Role::In, {}}, {2 * n, Role::InOut, {}}, {2 * n, Role::InOut, {}}},
                       [t](Backend& be, const std::vector<View>& b) { be.admm_tv(t, b[0], b[1], b[2]); }});
      const AdmmVParams a{planes, ny, nx, stride, h, w, mu1, 1.f / (1.f + mu1), 1.f / mu1};
      cases.push_back({"admm_v", v + " sensor " + dims({h, w}) + m, Parity::Exact, 0, "",
                       {{ns, Role::InOut, {}}, {size_t(planes) * h * w, Role::In, {}}, {n, Role::InOut, {}},
                        {n, Role::InOut, {}}},
                       [a](Backend& be, const std::vector<View>& b) { be.admm_v(a, b[0], b[1], b[2], b[3]); }});
      for (uint32_t nonneg : {0u, 1u}) {
        const AdmmRParams r{planes, ny, nx, stride, nonneg, mu2, mu3, 1.f / mu3, 1.f / (mu3 + 0.5f)};
        cases.push_back({"admm_r", v + (nonneg ? " nonneg" : " quadratic") + m, Parity::Exact, 0, "",
                         {{ns, Role::InOut, {}}, {2 * n, Role::In, {}}, {2 * n, Role::In, {}}, {2 * n, Role::InOut, {}}},
                         [r](Backend& be, const std::vector<View>& b) { be.admm_r(r, b[0], b[1], b[2], b[3]); }});
      }
    }
    std::vector<uint32_t> kernel_planes{1u};
    if (planes > 1) kernel_planes.push_back(planes);  // one PSF for all planes, or one per plane
    for (uint32_t kplanes : kernel_planes) {
      const AdmmXspecParams x{planes, kplanes, nx / 2 + 1, ny};
      const size_t c = x.plane_complex();
      cases.push_back({"admm_xspec", dims({planes, ny, nx / 2 + 1}) + " by " + std::to_string(kplanes) + " kernel plane(s)",
                       Parity::Exact, 0, "",
                       {{2 * planes * c, Role::InOut, {}}, {2 * planes * c, Role::InOut, {}},
                        {2 * kplanes * c, Role::In, {}}, {kplanes * c, Role::In, {}}},
                       [x](Backend& be, const std::vector<View>& b) { be.admm_xspec(x, b[0], b[1], b[2], b[3]); }});
    }
  }

  // The INR's encoding: 1 point, t (1 dim) at the paper's depths, (x', y') at up to 16 levels,
  // coordinates in [-1, 1] and, to exercise the range reduction, up to |p| = 1000.
  // Also into columns of a wider matrix (stride > width), and levels = 0 (a strided copy).
  // alpha 4.37 (coarse to fine): levels 0-3 full, 4 at 0.37, the rest 0; 1e30: all full.
  for (auto [n, dims, levels, range, stride, alpha] :
       {std::array<float, 6>{1, 1, 1, 1, 0, 1e30f}, {1000, 1, 6, 1, 0, 1e30f}, {4099, 2, 10, 1, 0, 4.37f},
        {16384, 2, 16, 1, 0, 1e30f}, {3000, 2, 12, 1000, 0, 1e30f}, {777, 1, 6, 1, 15, 1e30f}, {500, 2, 0, 1, 15, 1e30f}}) {
    const EncodeParams p{uint32_t(n), uint32_t(dims), uint32_t(levels), uint32_t(stride), alpha};
    const size_t np = size_t(p.n) * p.dims, nw = p.span();
    auto coords = [range](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      for (auto& v : d) v = rng.uniform(-range, range);
    };
    const std::string v = dims_of_encoding(p, range);
    // Strided: the columns between rows are the caller's and must come back unchanged (InOut).
    cases.push_back({"encode", v, Parity::Exact, 0, "",
                     {{np, Role::In, coords}, {nw, p.stride ? Role::InOut : Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.encode(p, b[0], b[1]); }});
    cases.push_back({"encode_backward", v, Parity::Exact, 0, "",
                     {{np, Role::In, coords}, {nw, Role::In, {}}, {np, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.encode_backward(p, b[0], b[1], b[2]); }});
  }

  // The hash-grid encoding: dense 2-D levels, hashed 2-D levels (a table of 2^8 entries, so the
  // finer levels collide), 3-D (x, y, t) with both, one point, coordinates beyond [-1, 1] (the
  // clamp), coarse to fine (alpha 2.4) and rows inside a wider matrix. The backward case adds
  // into an accumulator that already holds values (its carries), then finalizes it: the
  // accumulator's words are not floats, so the finalized gradient and the zeroed words are
  // what is compared.
  struct HashCase {
    uint32_t n, dims, levels, features, log2_size, base;
    float growth, range, alpha;
    uint32_t stride;
  };
  for (const HashCase& h : {HashCase{1, 2, 1, 1, 4, 2, 1.f, 1.f, 1e30f, 0}, HashCase{1000, 2, 4, 2, 12, 4, 1.5f, 1.f, 1e30f, 0},
                            HashCase{3001, 2, 6, 2, 8, 6, 1.6f, 1.2f, 2.4f, 0}, HashCase{777, 3, 5, 2, 10, 2, 1.7f, 1.f, 1e30f, 0},
                            HashCase{513, 3, 3, 4, 6, 3, 2.f, 1.1f, 1e30f, 0}, HashCase{400, 2, 3, 2, 10, 4, 1.5f, 1.f, 1e30f, 9}}) {
    const HashEncodeParams p{h.n, h.dims, h.levels, h.features, h.log2_size, h.base, h.growth, h.alpha, h.stride};
    const size_t np = size_t(p.n) * p.dims, nw = p.span(), nt = p.params();
    const float range = h.range;
    auto coords = [range](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      for (auto& v : d) v = rng.uniform(-range, range);
    };
    // Earlier sums: random 64-bit values within +-2^50 units (carries both ways), as words.
    auto words = [](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      for (size_t i = 0; i + 1 < d.size(); i += 2) {
        const uint64_t v = (rng.next() >> 13) - (uint64_t(1) << 50);
        const uint32_t lo = uint32_t(v), hi = uint32_t(v >> 32);
        std::memcpy(&d[i], &lo, 4);
        std::memcpy(&d[i + 1], &hi, 4);
      }
    };
    const std::string v = std::to_string(p.n) + " points x " + std::to_string(p.dims) + " dims, " + std::to_string(p.levels) +
                          " levels x " + std::to_string(p.features) + ", T 2^" + std::to_string(p.log2_size) + ", base " +
                          std::to_string(p.base) + " growth " + num(p.growth) + ", |p| <= " + num(range) +
                          (p.alpha < float(p.levels) ? ", alpha " + num(p.alpha) : "") +
                          (p.stride ? ", stride " + std::to_string(p.stride) : "");
    cases.push_back({"hash_encode", v, Parity::Exact, 0, "",
                     {{np, Role::In, coords}, {nt, Role::In, {}}, {nw, p.stride ? Role::InOut : Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.hash_encode(p, b[0], b[1], b[2]); }});
    cases.push_back({"hash_encode_backward", v, Parity::Exact, 0, "",
                     {{np, Role::In, coords}, {nw, Role::In, {}}, {2 * nt, Role::InOut, words}, {nt, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) {
                       be.hash_encode_backward(p, b[0], b[1], b[2]);
                       be.hash_grad_finalize({uint32_t(p.params()), 0}, b[2], b[3]);
                     }});
    cases.push_back({"hash_encode_backward_input", v, Parity::Exact, 0, "",
                     {{np, Role::In, coords}, {nt, Role::In, {}}, {nw, Role::In, {}}, {np, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.hash_encode_backward_input(p, b[0], b[1], b[2], b[3]); }});
  }
  for (auto [n, accumulate] : {std::array<uint32_t, 2>{1, 0}, {1000, 1}, {100003, 0}}) {
    const HashGradParams p{n, accumulate};
    auto words = [](std::vector<float>& d, uint64_t seed) {  // any 64-bit values
      Rng rng(seed);
      for (size_t i = 0; i + 1 < d.size(); i += 2) {
        const uint64_t v = rng.next() >> (rng.next() % 40);
        const uint32_t lo = uint32_t(v), hi = uint32_t(v >> 32);
        std::memcpy(&d[i], &lo, 4);
        std::memcpy(&d[i + 1], &hi, 4);
      }
    };
    cases.push_back({"hash_grad_finalize", "n=" + std::to_string(n) + (accumulate ? " accumulate" : ""), Parity::Exact, 0, "",
                     {{2 * size_t(n), Role::InOut, words}, {n, accumulate ? Role::InOut : Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.hash_grad_finalize(p, b[0], b[1]); }});
  }

  // MLP layers at the paper's shapes (Object MLP: encoding -> 256, 256 -> 256, 256 -> C; Motion
  // MLP: 2 + encoded t -> 64, 64 -> 2), a 1x1x1 layer, and strided rows (the output then
  // keeps the caller's values between rows: InOut). Then fp16 storage (--precision fp16): the
  // Object MLP's first (fp32 encoding in), hidden and last (fp32 z out) layers, a strided layer
  // and the smallest, their half tensors filled with halves.
  constexpr uint32_t kAll = kHalfIn | kHalfWeights | kHalfOut;
  for (auto [n, in, out, relu, pad, h] :
       {std::array<uint32_t, 6>{1, 1, 1, 1, 0, 0}, {1000, 34, 256, 1, 0, 0}, {777, 256, 256, 1, 0, 0}, {300, 256, 3, 0, 0, 0},
        {513, 15, 64, 1, 3, 0}, {129, 64, 2, 0, 5, 0}, {1, 2, 2, 1, 0, kAll}, {1000, 34, 256, 1, 0, kHalfWeights | kHalfOut},
        {777, 256, 256, 1, 0, kAll}, {300, 256, 3, 0, 0, kHalfIn | kHalfWeights}, {513, 16, 64, 1, 2, kAll}}) {
    const MlpParams p{n, in, out, in + pad, out + pad, relu, h};
    const bool hi = h & kHalfIn, hw = h & kHalfWeights, ho = h & kHalfOut;
    const size_t ni = size_t(n - 1) * p.in_stride + in, no = size_t(n - 1) * p.out_stride + out;
    auto slots = [](size_t e, bool half) { return half ? half_slots(e) : e; };
    auto fill = [](bool half, float a) { return half ? BufSpec::Fill(halves(-a, a)) : BufSpec::Fill(); };
    const std::string v = std::to_string(n) + " x " + std::to_string(in) + " -> " + std::to_string(out) + (relu ? " relu" : "") +
                          (pad ? " strided" : "") +
                          (h ? std::string(" fp16") + (hi ? " in" : "") + " weights" + (ho ? " out" : "") : "");
    const Role out_role = pad ? Role::InOut : Role::Out;
    cases.push_back({"mlp_forward", v, Parity::Exact, 0, "",
                     {{slots(ni, hi), Role::In, fill(hi, 1.f)}, {slots(p.weights(), hw), Role::In, fill(hw, 0.5f)},
                      {slots(no, ho), out_role, fill(ho, 1.f)}},
                     [p](Backend& be, const std::vector<View>& b) { be.mlp_forward(p, b[0], b[1], b[2]); }});
    MlpParams d = p;
    d.half = h & (kHalfIn | kHalfWeights);  // its output is a gradient: fp32
    cases.push_back({"mlp_backward_data", v, Parity::Exact, 0, "",
                     {{no, Role::In, {}}, {slots(p.weights(), hw), Role::In, fill(hw, 0.5f)}, {slots(ni, hi), Role::In, fill(hi, 1.f)},
                      {ni, out_role, {}}},
                     [d](Backend& be, const std::vector<View>& b) { be.mlp_backward_data(d, b[0], b[1], b[2], b[3]); }});
    for (uint32_t acc : {0u, 1u}) {
      if (h && !acc) continue;  // fp16: accumulating only
      const MlpGradParams g{n, in, out, in + pad, out + pad, acc, h & kHalfIn};
      cases.push_back({"mlp_backward_weights", v + (acc ? " accumulate" : ""), Parity::Exact, 0, "",
                       {{no, Role::In, {}}, {slots(ni, hi), Role::In, fill(hi, 1.f)}, {p.weights(), acc ? Role::InOut : Role::Out, {}}},
                       [g](Backend& be, const std::vector<View>& b) { be.mlp_backward_weights(g, b[0], b[1], b[2]); }});
    }
  }
  // The untrained network's convolutions (issue 13): 3x3 and 1x1, stride 1 and 2, odd and even
  // planes (stride 2 then reads the reflected row h), the smallest plane reflection allows, a
  // single channel each way, a layer of the udn's width, and planes whose weight gradient
  // takes several chunks (4 of 40 rows; rows of 5000, one a chunk).
  for (auto [cin, cout, h, w, k, s] : {std::array<uint32_t, 6>{3, 5, 7, 9, 3, 1}, {4, 6, 8, 8, 3, 2}, {5, 3, 9, 6, 3, 2},
                                       {8, 4, 5, 7, 1, 1}, {6, 2, 7, 5, 1, 2}, {2, 2, 2, 2, 3, 1}, {1, 1, 2, 3, 3, 2},
                                       {1, 1, 3, 3, 3, 1}, {16, 16, 32, 24, 3, 2}, {1, 2, 150, 100, 3, 1},
                                       {2, 1, 3, 5000, 1, 1}}) {
    const std::string v = std::to_string(cin) + " -> " + std::to_string(cout) + " channels, " + std::to_string(h) + "x" +
                          std::to_string(w) + ", " + std::to_string(k) + "x" + std::to_string(k) + ", stride " + std::to_string(s);
    const Conv2dParams p{cin, cout, h, w, k, s, 0};
    cases.push_back({"conv2d", v, Parity::Exact, 0, "", {{p.in_size(), Role::In, {}}, {p.weights(), Role::In, {}}, {p.out_size(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.conv2d(p, b[0], b[1], b[2]); }});
    cases.push_back({"conv2d_backward_data", v, Parity::Exact, 0, "",
                     {{p.out_size(), Role::In, {}}, {p.weights(), Role::In, {}}, {p.in_size(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.conv2d_backward_data(p, b[0], b[1], b[2]); }});
    for (uint32_t acc : {0u, 1u}) {
      Conv2dParams g = p;
      g.accumulate = acc;
      cases.push_back({"conv2d_backward_weights", v + (acc ? " accumulate" : ""), Parity::Exact, 0, "",
                       {{p.out_size(), Role::In, {}}, {p.in_size(), Role::In, {}}, {p.weights(), acc ? Role::InOut : Role::Out, {}}},
                       [g](Backend& be, const std::vector<View>& b) { be.conv2d_backward_weights(g, b[0], b[1], b[2]); }});
    }
  }
  // The untrained network's activation (slope 0.2, as the deep image prior) and upsampling: one
  // element, odd and even planes, a plane of one row or one pixel (every tap clamped).
  for (uint32_t n : {1u, 1000u, 100003u}) {
    const LeakyReluParams p{n, 0.2f};
    cases.push_back({"leaky_relu", "n=" + std::to_string(n), Parity::Exact, 0, "", {{n, Role::In, {}}, {n, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.leaky_relu(p, b[0], b[1]); }});
    cases.push_back({"leaky_relu_backward", "n=" + std::to_string(n), Parity::Exact, 0, "",
                     {{n, Role::In, {}}, {n, Role::In, {}}, {n, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.leaky_relu_backward(p, b[0], b[1], b[2]); }});
  }
  // Batch normalisation with one image's statistics: one value a channel (variance 0), odd
  // sizes, a channel of 100003 values and a layer of the udn's width; stats as the forward
  // pass leaves them (inv and gamma inv of either sign are fine for the arithmetic).
  for (auto [channels, n] : {std::array<uint32_t, 2>{1, 1}, {3, 63}, {5, 1000}, {2, 100003}, {128, 1024}}) {
    const BatchNormParams p{channels, n, 1e-5f};
    const std::string v = std::to_string(channels) + " channels of " + std::to_string(n);
    cases.push_back({"batch_norm", v, Parity::Exact, 0, "",
                     {{p.size(), Role::In, {}}, {2 * size_t(channels), Role::In, {}}, {p.size(), Role::Out, {}}, {3 * size_t(channels), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.batch_norm(p, b[0], b[1], b[2], b[3]); }});
    cases.back().device_bound = kDeviceBound;
    cases.push_back({"batch_norm_backward", v, Parity::Exact, 0, "",
                     {{p.size(), Role::In, {}}, {3 * size_t(channels), Role::In, {}}, {2 * size_t(channels), Role::Out, {}}, {p.size(), Role::InOut, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.batch_norm_backward(p, b[0], b[1], b[2], b[3]); }});
  }
  for (auto [planes, h, w] : {std::array<uint32_t, 3>{1, 1, 1}, {2, 1, 5}, {3, 7, 9}, {4, 8, 8}, {16, 32, 24}}) {
    const UpsampleParams p{planes, h, w};
    const std::string v = std::to_string(planes) + " planes of " + std::to_string(h) + "x" + std::to_string(w);
    cases.push_back({"upsample2x", v, Parity::Exact, 0, "", {{p.in_size(), Role::In, {}}, {p.out_size(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.upsample2x(p, b[0], b[1]); }});
    cases.push_back({"upsample2x_backward", v, Parity::Exact, 0, "", {{p.out_size(), Role::In, {}}, {p.in_size(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.upsample2x_backward(p, b[0], b[1]); }});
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
  // Fused MLPs: the Object MLP of the paper (8 x 256) and of the small preset over a partial
  // last tile, the Motion MLP (2 x 64 to 2), a single point and the widest layers allowed.
  // fp16 storage: weights and hidden layers as halves (the first and last fp32 cases' shapes).
  for (auto [n, in, width, depth, out, half] :
       {std::array<uint32_t, 6>{1, 1, 1, 1, 1, 0}, {300, 14, 256, 8, 1, 0}, {1001, 14, 64, 4, 3, 0}, {517, 11, 64, 2, 2, 0},
        {40, 256, 256, 1, 256, 0}, {1, 1, 2, 1, 1, 1}, {300, 14, 256, 8, 1, 1}, {1001, 14, 64, 4, 3, 1}, {517, 11, 64, 2, 2, 1}}) {
    const MlpFusedParams p{n, in, width, depth, out, half};
    const std::string v = std::to_string(n) + " x " + std::to_string(in) + " -> " + std::to_string(depth) + " x " +
                          std::to_string(width) + " -> " + std::to_string(out) + (half ? " fp16" : "");
    const BufSpec::Fill w_fill = half ? BufSpec::Fill(halves(-0.5f, 0.5f)) : BufSpec::Fill();
    const BufSpec::Fill a_fill = half ? BufSpec::Fill(halves(-1.f, 1.f)) : BufSpec::Fill();
    // The ReLUs' inputs from N(0, 1)-like weights keep about half of each layer alive.
    cases.push_back({"mlp_fused_forward", v, Parity::Exact, 0, "",
                     {{size_t(n) * in, Role::In, {}}, {p.weight_slots(), Role::In, w_fill}, {p.acts(), Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.mlp_fused_forward(p, b[0], b[1], b[2]); }});
    // deltas: the last region is read, the rest written (InOut keeps the check honest about both).
    cases.push_back({"mlp_fused_backward", v, Parity::Exact, 0, "",
                     {{p.weight_slots(), Role::In, w_fill}, {p.acts(), Role::In, a_fill}, {p.deltas(), Role::InOut, {}},
                      {size_t(n) * in, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.mlp_fused_backward(p, b[0], b[1], b[2], b[3]); }});
  }
  // Every layer's weight gradient in one op: one frame, two and three frames (the batched step),
  // with and without accumulating onto an earlier gradient, the widest layers allowed.
  for (auto [n, in, width, depth, out, frames, acc, half] :
       {std::array<uint32_t, 8>{1, 1, 1, 1, 1, 1, 0, 0}, {300, 14, 256, 8, 1, 1, 1, 0}, {1002, 14, 64, 4, 3, 2, 0, 0},
        {519, 11, 64, 2, 2, 3, 1, 0}, {40, 256, 256, 1, 256, 2, 0, 0}, {1024, 14, 64, 2, 3, 2, 1, 0},
        {300, 14, 256, 8, 1, 1, 1, 1}, {1002, 14, 64, 4, 3, 2, 0, 1}, {519, 11, 64, 2, 2, 3, 1, 1}}) {
    const MlpFusedGradParams p{{n, in, width, depth, out, half}, frames, acc};
    const std::string v = std::to_string(frames) + " frame(s) x " + std::to_string(n / frames) + " x " + std::to_string(in) +
                          " -> " + std::to_string(depth) + " x " + std::to_string(width) + " -> " + std::to_string(out) +
                          (acc ? " accumulate" : "") + (half ? " fp16" : "");
    const BufSpec::Fill a_fill = half ? BufSpec::Fill(halves(-1.f, 1.f)) : BufSpec::Fill();
    cases.push_back({"mlp_fused_backward_weights", v, Parity::Exact, 0, "",
                     {{p.net.deltas(), Role::In, {}}, {p.net.act_offset(depth), Role::In, a_fill}, {size_t(n) * in, Role::In, {}},
                      {p.net.weights(), acc ? Role::InOut : Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.mlp_fused_backward_weights(p, b[0], b[1], b[2], b[3]); }});
  }
  // The weight gradients' second pass: one part (a copy, or one sum), several, a long vector.
  for (auto [n, parts, acc] : {std::array<uint32_t, 3>{1, 1, 0}, {1, 1, 1}, {1000, 7, 0}, {1000, 7, 1}, {100003, 3, 1}}) {
    const SumPartialsParams p{n, parts, acc};
    cases.push_back({"sum_partials", "n=" + std::to_string(n) + " parts=" + std::to_string(parts) + (acc ? " accumulate" : ""),
                     Parity::Exact, 0, "", {{size_t(n) * parts, Role::In, {}}, {n, acc ? Role::InOut : Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.sum_partials(p, b[0], b[1]); }});
  }
  // The output activation, z from -8 to 8 (saturation on both sides) at 1 and 3 channels.
  for (auto [n, ch, kind] : {std::array<uint32_t, 3>{1, 1, 0}, {4099, 1, 0}, {1000, 3, 0}, {4099, 1, 1}, {1000, 3, 2}}) {
    const InrOutputParams p{n, ch, 1.7f, kind};
    const size_t e = size_t(n) * ch;
    auto wide = [](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      for (auto& x : d) x = rng.uniform(-8.f, 8.f);
    };
    const std::string v = std::to_string(n) + " x " + std::to_string(ch) + " kind " + std::to_string(kind);
    cases.push_back({"inr_output", v, Parity::Exact, 0, "", {{e, Role::In, wide}, {e, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.inr_output(p, b[0], b[1]); }});
    cases.back().device_bound = kDeviceBound;
    cases.push_back({"inr_output_backward", v, Parity::Exact, 0, "",
                     {{e, Role::In, wide}, {e, Role::In, {}}, {e, Role::Out, {}}},
                     [p](Backend& be, const std::vector<View>& b) { be.inr_output_backward(p, b[0], b[1], b[2]); }});
    cases.back().device_bound = kDeviceBound;
  }
  // The TV prior's gradient: one pixel (both differences 0), one row, one column, odd planes,
  // two frames of 72 x 96; eps2 small (near the kinks) and large. Accumulated into g.
  for (auto [w, h, planes] : {std::array<uint32_t, 3>{1, 1, 1}, {17, 1, 2}, {1, 13, 1}, {37, 23, 3}, {96, 72, 2}})
    for (float eps2 : {1e-8f, 1e-2f}) {
      const TvGradParams p{w, h, planes, 0.37f, eps2};
      const size_t e = size_t(w) * h * planes;
      cases.push_back({"tv_grad", std::to_string(planes) + " planes of " + std::to_string(h) + "x" + std::to_string(w) + ", eps2 " + num(eps2),
                       Parity::Exact, 0, "", {{e, Role::In, {}}, {e, Role::InOut, {}}},
                       [p](Backend& be, const std::vector<View>& b) { be.tv_grad(p, b[0], b[1]); }});
      cases.back().device_bound = kDeviceBound;
    }
  // The motion-TV prior's gradient: one frame (no pairs), two and three frames, a frame pair of
  // 72 x 96 points; eps2 small (near the kink) and large. Accumulated into g.
  for (auto [points, frames] : {std::array<uint32_t, 2>{5, 1}, {1, 2}, {257, 3}, {6912, 2}})
    for (float eps2 : {1e-8f, 1e-2f}) {
      const MotionTvGradParams p{points, frames, 0.37f, eps2};
      const size_t e = size_t(points) * frames * 2;
      cases.push_back({"motion_tv_grad", std::to_string(frames) + " frames of " + std::to_string(points) + " points, eps2 " + num(eps2),
                       Parity::Exact, 0, "", {{e, Role::In, {}}, {e, Role::InOut, {}}},
                       [p](Backend& be, const std::vector<View>& b) { be.motion_tv_grad(p, b[0], b[1]); }});
      cases.back().device_bound = kDeviceBound;
    }
  // Adam at step 1 and step 1000 (bias corrections 10 / 1000 and 1.58 / 1.58), v >= 0.
  for (auto [n, c1, c2] : {std::array<float, 3>{1, 10.f, 1000.f}, {100003, 1.58f, 1.58f}}) {
    const AdamParams p{uint32_t(n), 1e-3f, 0.9f, 0.999f, 1e-8f, c1, c2};
    auto nonneg = [](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      for (auto& x : d) x = rng.uniform(0.f, 1.f);
    };
    cases.push_back({"adam", "n=" + std::to_string(p.n) + " c1=" + num(c1), Parity::Exact, 0, "",
                     {{p.n, Role::In, {}}, {p.n, Role::InOut, {}}, {p.n, Role::InOut, {}}, {p.n, Role::InOut, nonneg}},
                     [p](Backend& be, const std::vector<View>& b) { be.adam(p, b[0], b[1], b[2], b[3]); }});
    cases.back().device_bound = kDeviceBound;
  }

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
  return cases;
}

}  // namespace stinr
