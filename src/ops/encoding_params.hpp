#pragma once
// The parameters of the INR's encodings, sinusoidal and hash grid (included by
// ops/op_params.hpp, where the op list names their ops). The push-constant layouts are mirrored
// in shaders/common/*.glsl: the static_asserts pin the sizes.
#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace stinr {

// The sinusoidal encoding of the space-time INR, per point (n points of `dims` coordinates,
// dense, point-major) and level k < levels:
//   out[i] = [p_0 .. p_(D-1), then for k, for d: sin(2^k pi p_d), cos(2^k pi p_d)],
// width() = D (1 + 2 L) floats per point, sin and cos from shaders/common/sincos_turns.glsl,
// written in rows of row() = stride floats (0: width()), so an encoding can fill columns of a
// wider input matrix (the view's offset picks the first column). levels = 0 copies p.
// encode_backward: dp_d = g[p_d] + sum over k ascending of w_k (g[sin] cos - g[cos] sin),
// w_k = float(pi) 2^k (doubling is exact), each term rounded in that order.
// Coarse to fine (as BARF, Lin et al. 2021): level k is weighted by w_k = clamp(alpha - k, 0, 1)
// (alpha >= levels: every weight 1, the plain encoding; the identity columns always 1), and
// encode_backward applies the same weights.
struct EncodeParams {
  uint32_t n, dims, levels, stride;
  float alpha = 1e30f;
  uint32_t width() const { return dims * (1 + 2 * levels); }
  uint32_t row() const { return stride ? stride : width(); }
  size_t span() const { return n ? size_t(n - 1) * row() + width() : 0; }  // floats the wide side covers
};

// The multiresolution hash-grid encoding (Mueller et al. 2022) of n points of `dims` (2 or 3)
// coordinates in [-1, 1] (dense rows), written in rows of row() = stride floats (0: width()):
//   out[pt][l F + j] = w_l * sum over the 2^dims cell corners k ascending of c_k table_l[idx_k][j],
// l < levels, j < features. Level l has res_l = floor(base * growth^l) cells a side (the power
// as l float products, each rounded); the coordinate maps to u_d = clamp((p_d + 1) / 2, 0, 1)
// res_l, cell c_d = min(floor(u_d), res_l - 1), fraction f_d = u_d - c_d, corner weight c_k the
// product over d ascending of f_d or 1 - f_d. A level's table holds min(T, (res_l + 1)^dims)
// entries of `features` floats, T = 2^log2_size: dense indexing (sum_d x_d (res_l + 1)^d) where
// the grid fits, else the spatial hash x_0 ^ x_1 2654435761 ^ x_2 805459861 mod T. Tables are
// level after level (entry-major). w_l = clamp(alpha - l, 0, 1): coarse to fine, as EncodeParams.
// The shared arithmetic is shaders/common/hash_grid.glsl, included by both faces.
// hash_encode_backward: dL/d(table) as 64-bit fixed point (kHashFixedBits fractional bits, two
// uint words per value, low then high) added into an accumulator: each contribution
// (w_l g[pt][l F + j]) c_k, clamped to +-2^61 units, rounded to the nearest unit; integer sums
// do not depend on their order, so atomics give the same bits as any serial order.
// hash_grad_finalize (HashGradParams): grad[i] = (or +=) the accumulator's value as a float
// (magnitude's high word x 2^32 + its low word, each converted to float, times 2^-kHashFixedBits),
// and the accumulator is zeroed for the next step.
// hash_encode_backward_input: dL/dp_d = sum over levels ascending of (w_l res_l / 2) sum over
// corners ascending of (dc_k/du_d) (sum_j g_j table[idx_k][j]) where p_d is inside [-1, 1], else
// no term (the clamp).
constexpr uint32_t kHashFixedBits = 40;
struct HashEncodeParams {
  uint32_t n, dims, levels, features, log2_size, base;
  float growth, alpha = 1e30f;
  uint32_t stride = 0;
  uint32_t width() const { return levels * features; }
  uint32_t row() const { return stride ? stride : width(); }
  size_t span() const { return n ? size_t(n - 1) * row() + width() : 0; }
  uint32_t table_size() const { return 1u << log2_size; }
  // Entries of level l and the table's floats (the host's copy of the shaders' arithmetic).
  uint32_t resolution(uint32_t l) const {
    float s = float(base);
    for (uint32_t i = 0; i < l; ++i) s = s * growth;
    return uint32_t(s);
  }
  uint32_t level_entries(uint32_t l) const {
    const uint64_t r = uint64_t(resolution(l)) + 1;
    uint64_t e = 1;
    for (uint32_t d = 0; d < dims; ++d) e = std::min<uint64_t>(e * r, table_size());
    return uint32_t(e);
  }
  size_t params() const {
    size_t e = 0;
    for (uint32_t l = 0; l < levels; ++l) e += level_entries(l);
    return e * features;
  }
};
// n accumulator values (2 n uint words) to n floats.
struct HashGradParams {
  uint32_t n, accumulate;
};

static_assert(sizeof(EncodeParams) == 20 && sizeof(HashEncodeParams) == 36 && sizeof(HashGradParams) == 8,
              "push-constant layouts are mirrored in shaders/");

}  // namespace stinr
