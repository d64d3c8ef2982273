// Mirrors shaders/hash_encode.comp, hash_encode_backward.comp, hash_encode_backward_input.comp
// and hash_grad_finalize.comp: the arithmetic comes from the same source,
// shaders/common/hash_grid.glsl, included here as C++.
#include <cmath>
#include <algorithm>
#include <cstring>
#include <vector>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {
namespace {
using std::floor;
using uint = uint32_t;
#define STINR_PRECISE
#define STINR_OUT(T) T&
#include "common/hash_grid.glsl"
#undef STINR_OUT
#undef STINR_PRECISE

// A point's cells and fractions on one level.
struct Cell {
  uint c[3] = {0, 0, 0};
  float f[3] = {0, 0, 0};
  bool inside[3] = {false, false, false};
};
Cell cell_of(const float* p, uint dims, uint res) {
  Cell x;
  for (uint d = 0; d < dims; ++d) stinr_grid_cell(p[d], res, x.c[d], x.f[d], x.inside[d]);
  return x;
}
}  // namespace

// The CPU walks a block of points level by level (each level's geometry once per block); every
// output is the same expression as the shader's, so the order of the loops does not matter.
void hash_encode(const HashEncodeParams& p, const float* in, const float* table, float* out) {
  const uint D = p.dims, F = p.features, W = p.row();
  parallel_for(p.n, [&](size_t i0, size_t i1) {
    for (uint l = 0; l < p.levels; ++l) {
      const StinrLevel L = stinr_grid_level(p.base, p.growth, p.log2_size, D, l);
      const float lw = stinr_grid_level_weight(p.alpha, l);
      for (size_t pt = i0; pt < i1; ++pt) {
        const Cell x = cell_of(in + pt * D, D, L.res);
        float* o = out + pt * W + size_t(l) * F;
        for (uint j = 0; j < F; ++j) {
          float acc = 0.f;
          for (uint k = 0; k < (1u << D); ++k) {
            const uint e = L.first + stinr_grid_index(L, D, p.log2_size, x.c[0], x.c[1], x.c[2], k);
            const float t = stinr_grid_weight(D, x.f[0], x.f[1], x.f[2], k) * table[size_t(e) * F + j];
            acc = acc + t;
          }
          o[j] = lw * acc;
        }
      }
    }
  }, 256);
}

void hash_encode_backward(const HashEncodeParams& p, const float* in, const float* grad_out, float* accum) {
  // A thread owns whole levels (their table regions do not overlap) and adds every point's
  // contributions in 64-bit integers, which wrap as the shader's two-word atomics do.
  const uint D = p.dims, F = p.features, W = p.row();
  parallel_for(p.levels, [&](size_t l0, size_t l1) {
    std::vector<uint64_t> acc;
    for (uint l = uint(l0); l < uint(l1); ++l) {
      const StinrLevel L = stinr_grid_level(p.base, p.growth, p.log2_size, D, l);
      const size_t first = size_t(L.first) * F, count = size_t(L.entries) * F;
      acc.resize(count);
      std::memcpy(acc.data(), accum + 2 * first, count * 8);
      const float lw = stinr_grid_level_weight(p.alpha, l);
      for (uint pt = 0; pt < p.n; ++pt) {
        const Cell x = cell_of(in + size_t(pt) * D, D, L.res);
        const float* g = grad_out + size_t(pt) * W + size_t(l) * F;
        for (uint k = 0; k < (1u << D); ++k) {
          const uint e = stinr_grid_index(L, D, p.log2_size, x.c[0], x.c[1], x.c[2], k);
          const float w = stinr_grid_weight(D, x.f[0], x.f[1], x.f[2], k);
          for (uint j = 0; j < F; ++j) {
            const float gl = lw * g[j];
            uint lo, hi;
            stinr_fixed_split(gl * w, lo, hi);
            acc[size_t(e) * F + j] += uint64_t(lo) | (uint64_t(hi) << 32);
          }
        }
      }
      std::memcpy(accum + 2 * first, acc.data(), count * 8);
    }
  }, 1);
}

void hash_encode_backward_input(const HashEncodeParams& p, const float* in, const float* table, const float* grad_out,
                                float* grad_in) {
  // Level by level over a block of points, each point's sum kept in ascending level order.
  const uint D = p.dims, F = p.features, W = p.row();
  parallel_for(p.n, [&](size_t i0, size_t i1) {
    std::vector<float> grad((i1 - i0) * D, 0.f);
    for (uint l = 0; l < p.levels; ++l) {
      const StinrLevel L = stinr_grid_level(p.base, p.growth, p.log2_size, D, l);
      const float half_res = 0.5f * float(L.res);
      const float scale = stinr_grid_level_weight(p.alpha, l) * half_res;
      for (size_t pt = i0; pt < i1; ++pt) {
        const Cell x = cell_of(in + pt * D, D, L.res);
        const float* g = grad_out + pt * W + size_t(l) * F;
        float s[3] = {0, 0, 0};
        for (uint k = 0; k < (1u << D); ++k) {
          const uint e = L.first + stinr_grid_index(L, D, p.log2_size, x.c[0], x.c[1], x.c[2], k);
          float v = 0.f;
          for (uint j = 0; j < F; ++j) {
            const float t = g[j] * table[size_t(e) * F + j];
            v = v + t;
          }
          for (uint d = 0; d < D; ++d) {
            const float t = stinr_grid_dweight(D, x.f[0], x.f[1], x.f[2], k, d) * v;
            s[d] = s[d] + t;
          }
        }
        float* gp = &grad[(pt - i0) * D];
        for (uint d = 0; d < D; ++d)
          if (x.inside[d]) {
            const float t = scale * s[d];
            gp[d] = gp[d] + t;
          }
      }
    }
    std::copy(grad.begin(), grad.end(), grad_in + i0 * D);
  }, 256);
}

void hash_grad_finalize(const HashGradParams& p, float* accum, float* grad) {
  parallel_for(p.n, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) {
      uint w[2];
      std::memcpy(w, accum + 2 * i, 8);
      const float v = stinr_fixed_value(w[0], w[1]);
      std::memset(accum + 2 * i, 0, 8);
      grad[i] = p.accumulate ? grad[i] + v : v;
    }
  }, 4096);
}

}  // namespace stinr::cpu_ref
