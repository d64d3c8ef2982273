// Kernel-check cases: The INR's encodings: the sinusoidal encoding and the hash grid, forward and backward.
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "check/kernel_cases.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cases {

void add_encoding_cases(std::vector<KernelCase>& cases) {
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
}

}  // namespace stinr::cases
