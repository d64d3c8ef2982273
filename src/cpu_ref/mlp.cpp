// Mirrors shaders/mlp_forward.comp, mlp_backward_data.comp and mlp_backward_weights.comp: every
// output element is the same sum in the same ascending order, each product and sum rounded on
// its own. The loops are arranged for the CPU (register blocks of 4 points or outputs by 16
// consecutive elements, in vectors whose lanes are each the scalar operation: no
// reassociation, and -ffp-contract=off keeps products and sums unfused) without changing any
// element's order. The block kernels work on 16 consecutive outputs or inputs at a time, held
// as parts of the widest vector the CPU has: one 16-lane vector with AVX-512, two of 8 lanes
// with AVX2, four of 4 otherwise (chosen once at run time). Each width gets its own vector type
// because GCC lowers a vector wider than the target's registers through the stack (measured:
// a 64-byte vector in the AVX2 build ran the MLP kernels at 11-12% of the FMA peak). The same
// operations on every lane, so the same bits at every width.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/threads.hpp"
#include "cpu_ref/half.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

namespace {
// kV consecutive elements a block; kPMax points (or outputs) at most a block: Q = 8 with the
// 32 AVX-512 registers, 4 otherwise (blocks(L): 8 blocks of two AVX2 or four baseline vectors
// would not fit their 16 registers).
constexpr size_t kPMax = 8, kV = 16;
constexpr int blocks(int L) { return L == 16 ? 8 : 4; }
size_t round_up(size_t v, size_t m) { return (v + m - 1) / m * m; }
// GCC notes that passing a wide vector by value changes the ABI; these helpers are inlined into
// functions nothing outside calls, so it does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
#define STINR_INLINE inline __attribute__((always_inline))

// kV consecutive floats as kV / L vectors of L lanes.
template <int L>
struct Block {
  typedef float part __attribute__((vector_size(4 * L)));
  static constexpr int kParts = int(kV) / L;
  part v[kParts];
};
// Part by part (one copy of the whole block goes through the stack).
template <int L>
STINR_INLINE Block<L> loadv(const float* p) {
  Block<L> b;
  for (int k = 0; k < Block<L>::kParts; ++k) __builtin_memcpy(&b.v[k], p + k * L, sizeof b.v[k]);
  return b;
}
template <int L>
STINR_INLINE void storev(float* p, const Block<L>& b) {
  for (int k = 0; k < Block<L>::kParts; ++k) __builtin_memcpy(p + k * L, &b.v[k], sizeof b.v[k]);
}
// acc + w x, lane by lane: a product and a sum, each rounded.
template <int L>
STINR_INLINE Block<L> madd(const Block<L>& acc, const Block<L>& w, float x) {
  Block<L> r;
  for (int k = 0; k < Block<L>::kParts; ++k) r.v[k] = acc.v[k] + w.v[k] * x;
  return r;
}

// acc[q] (kV outputs j0.. of point q) = b + sum_i wt[i][j0..] x[q][i], ascending i.
template <int L, int Q = blocks(L)>
STINR_INLINE void forward_block(const float* wt, size_t Jp, size_t j0, const float* bias, const float* const* x, size_t I,
                                float* acc) {
  Block<L> a[Q];
  for (int q = 0; q < Q; ++q) a[q] = loadv<L>(bias + j0);
  for (size_t i = 0; i < I; ++i) {
    const Block<L> w = loadv<L>(wt + i * Jp + j0);
    for (int q = 0; q < Q; ++q) a[q] = madd(a[q], w, x[q][i]);
  }
  for (int q = 0; q < Q; ++q) storev(acc + q * kV, a[q]);
}

// acc[q] (kV inputs i0.. of point q) = sum_j wp[j][i0..] d[q][j], ascending j.
template <int L, int Q = blocks(L)>
STINR_INLINE void backward_data_block(const float* wp, size_t Ip, size_t i0, const float* const* d, size_t J,
                                      float* acc) {
  Block<L> a[Q] = {};
  for (size_t j = 0; j < J; ++j) {
    const Block<L> w = loadv<L>(wp + j * Ip + i0);
    for (int q = 0; q < Q; ++q) a[q] = madd(a[q], w, d[q][j]);
  }
  for (int q = 0; q < Q; ++q) storev(acc + q * kV, a[q]);
}

// s[q][i0..] += sum over nc points of d[n][q] a[n][i0..], ascending n; a rows of a_stride.
template <int L, int Q = blocks(L)>
STINR_INLINE void weights_block(const float* a, size_t a_stride, const float* d, size_t d_stride, size_t jb, size_t nc,
                                float* s, size_t s_stride) {
  Block<L> acc[Q];
  for (int q = 0; q < Q; ++q) acc[q] = loadv<L>(s + q * s_stride);
  for (size_t n = 0; n < nc; ++n) {
    const Block<L> av = loadv<L>(a + n * a_stride);
    const float* dn = d + n * d_stride;
    for (int q = 0; q < Q; ++q) acc[q] = madd(acc[q], av, size_t(q) < jb ? dn[q] : 0.f);
  }
  for (int q = 0; q < Q; ++q) storev(s + q * s_stride, acc[q]);
}

// The epilogues of a full block of kV values, without a branch per element (a ReLU's signs are
// data, and a mispredicted branch per value cost the backward pass more than its sums):
//   relu: o[c] = x[c] > 0 ? x[c] : 0 (NaN and -0 give +0, as !(x > 0) ? 0 : x does);
//   mask: o[c] = a[c] > 0 ? r[c] : 0.
// Selections, not arithmetic: the bits are those of the scalar loops.
template <int L>
STINR_INLINE void relu_block(const float* x, float* o) {
  typedef int ipart __attribute__((vector_size(4 * L)));
  const Block<L> b = loadv<L>(x);
  Block<L> r;
  for (int k = 0; k < Block<L>::kParts; ++k) {
    const ipart m = b.v[k] > 0.f;
    r.v[k] = (typename Block<L>::part)((ipart)b.v[k] & m);
  }
  storev(o, r);
}
template <int L>
STINR_INLINE void mask_block(const float* r, const float* a, float* o) {
  typedef int ipart __attribute__((vector_size(4 * L)));
  const Block<L> rv = loadv<L>(r), av = loadv<L>(a);
  Block<L> out;
  for (int k = 0; k < Block<L>::kParts; ++k) {
    const ipart m = av.v[k] > 0.f;
    out.v[k] = (typename Block<L>::part)((ipart)rv.v[k] & m);
  }
  storev(o, out);
}

// One entry point per block kernel and width, compiled for its instruction set; width() picks
// the widest the CPU runs.
// STINR_CPU_VECTOR_LANES (4, 8 or 16) asks for a narrower width than the CPU's, so that a test
// can run each width's kernels on one machine.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define STINR_WIDTHS(X) X(16, __attribute__((target("avx512f")))) X(8, __attribute__((target("avx2")))) X(4, )
int widest() { return __builtin_cpu_supports("avx512f") ? 16 : __builtin_cpu_supports("avx2") ? 8 : 4; }
#else
#define STINR_WIDTHS(X) X(4, )
int widest() { return 4; }
#endif
int width() {
  const int w = widest();
  const char* e = std::getenv("STINR_CPU_VECTOR_LANES");
  if (!e || !*e) return w;
  const std::string v = e;
  if (v != "4" && v != "8" && v != "16")
    throw Error(ErrorKind::BadInput, "STINR_CPU_VECTOR_LANES='" + v + "': expected 4, 8 or 16");
  return std::min(w, std::stoi(v));
}
#define STINR_ENTRY(L, attr)                                                                                          \
  attr void forward_block_##L(const float* wt, size_t Jp, size_t j0, const float* bias, const float* const* x,        \
                              size_t I, float* acc) {                                                                 \
    forward_block<L>(wt, Jp, j0, bias, x, I, acc);                                                                    \
  }                                                                                                                   \
  attr void backward_data_block_##L(const float* wp, size_t Ip, size_t i0, const float* const* d, size_t J,           \
                                    float* acc) {                                                                     \
    backward_data_block<L>(wp, Ip, i0, d, J, acc);                                                                    \
  }                                                                                                                   \
  attr void weights_block_##L(const float* a, size_t a_stride, const float* d, size_t d_stride, size_t jb, size_t nc, \
                              float* s, size_t s_stride) {                                                            \
    weights_block<L>(a, a_stride, d, d_stride, jb, nc, s, s_stride);                                                  \
  }                                                                                                                   \
  attr void relu_block_##L(const float* x, float* o) { relu_block<L>(x, o); }                                         \
  attr void mask_block_##L(const float* r, const float* a, float* o) { mask_block<L>(r, a, o); }
STINR_WIDTHS(STINR_ENTRY)
#undef STINR_ENTRY

struct BlockKernels {
  decltype(&forward_block_4) forward;
  decltype(&backward_data_block_4) backward_data;
  decltype(&weights_block_4) weights;
  decltype(&relu_block_4) relu;
  decltype(&mask_block_4) mask;
  int lanes;
  size_t points;  // Q, the points (or outputs) of a block: blocks(lanes)
};
const BlockKernels& kernels() {
  static const BlockKernels k = [] {
    const int w = width();
#define STINR_PICK(L, attr) \
  if (w == L) return BlockKernels{&forward_block_##L, &backward_data_block_##L, &weights_block_##L, &relu_block_##L, &mask_block_##L, L, size_t(blocks(L))};
    STINR_WIDTHS(STINR_PICK)
#undef STINR_PICK
    return BlockKernels{&forward_block_4, &backward_data_block_4, &weights_block_4, &relu_block_4, &mask_block_4, 4, size_t(blocks(4))};
  }();
  return k;
}
}  // namespace

int vector_lanes() { return kernels().lanes; }

std::string mlp_vector_path() {
  const int w = kernels().lanes;
  return std::string(w == 16 ? "AVX-512" : w == 8 ? "AVX2" : "baseline") + ", " + std::to_string(w) + " lanes";
}

// fp16 tensors (MlpParams::half) are widened, exactly, where the block kernels read them (a
// block's rows, a slice's rows) and its outputs narrowed where they are written (half.cpp):
// the shaders read and write halves at the same points of the same fp32 sums, so the bits
// agree, and no whole tensor is converted (but the weights, by widened_halves).

void mlp_forward(const MlpParams& p, const float* in, const float* weights, float* out) {
  const size_t I = p.in_dim, J = p.out_dim, Jp = round_up(J, kV);
  const bool half_in = p.half & kHalfIn, half_out = p.half & kHalfOut;
  std::vector<float> wide;  // fp16 weights, widened
  if (p.half & kHalfWeights) wide = widened_halves(weights, p.weights());
  const float* W = p.half & kHalfWeights ? wide.data() : weights;
  const float* bias = W + I * J;
  // W transposed and padded with zero columns: row i holds W[.][i], contiguous over j.
  std::vector<float> wt(I * Jp, 0.f), bp(Jp, 0.f), zero(I, 0.f);
  for (size_t j = 0; j < J; ++j)
    for (size_t i = 0; i < I; ++i) wt[i * Jp + j] = W[j * I + i];
  std::copy(bias, bias + J, bp.begin());
  const auto forward = kernels().forward;  // picked once per op, not per block
  const auto relu = kernels().relu;
  const size_t kP = kernels().points;
  parallel_for((size_t(p.n) + kP - 1) / kP, [&](size_t b0, size_t b1) {
    float acc[kPMax * kV], o16[kV];
    std::vector<float> rows(half_in ? kP * I : 0);  // fp16 input: the block's rows, widened
    for (size_t b = b0; b < b1; ++b) {
      const size_t n0 = b * kP, nb = std::min(kP, size_t(p.n) - n0);
      const float* x[kPMax];
      for (size_t q = 0; q < kP; ++q) {
        x[q] = q < nb ? in + (n0 + q) * p.in_stride : zero.data();
        if (half_in && q < nb) {
          widen_halves(in, (n0 + q) * p.in_stride, I, rows.data() + q * I);
          x[q] = rows.data() + q * I;
        }
      }
      for (size_t j0 = 0; j0 < Jp; j0 += kV) {
        forward(wt.data(), Jp, j0, bp.data(), x, I, acc);
        const size_t cb = std::min(kV, J - j0);
        for (size_t q = 0; q < nb; ++q) {
          const size_t e = (n0 + q) * p.out_stride + j0;
          float* o = half_out ? o16 : out + e;
          if (p.relu && cb == kV) relu(acc + q * kV, o);
          else
            for (size_t c = 0; c < cb; ++c) o[c] = p.relu && !(acc[q * kV + c] > 0.f) ? 0.f : acc[q * kV + c];
          if (half_out) narrow_halves(o16, cb, out, e);  // cb and e even (backend_checks.cpp)
        }
      }
    }
  }, 4);
}

void mlp_backward_data(const MlpParams& p, const float* dout, const float* weights, const float* in, float* din) {
  const size_t I = p.in_dim, J = p.out_dim, Ip = round_up(I, kV);
  const bool half_in = (p.half & kHalfIn) && p.relu;  // the mask's activations as halves
  std::vector<float> wide;
  if (p.half & kHalfWeights) wide = widened_halves(weights, p.weights());
  const float* W = p.half & kHalfWeights ? wide.data() : weights;
  // W padded with zero columns: row j holds W[j][.], contiguous over i.
  std::vector<float> wp(J * Ip, 0.f), zero(J, 0.f);
  for (size_t j = 0; j < J; ++j) std::copy(W + j * I, W + (j + 1) * I, wp.begin() + long(j * Ip));
  const auto backward_data = kernels().backward_data;
  const auto mask = kernels().mask;
  const size_t kP = kernels().points;
  parallel_for((size_t(p.n) + kP - 1) / kP, [&](size_t b0, size_t b1) {
    float acc[kPMax * kV], a16[kV];
    for (size_t b = b0; b < b1; ++b) {
      const size_t n0 = b * kP, nb = std::min(kP, size_t(p.n) - n0);
      const float* d[kPMax];
      for (size_t q = 0; q < kP; ++q) d[q] = q < nb ? dout + (n0 + q) * p.out_stride : zero.data();
      for (size_t i0 = 0; i0 < Ip; i0 += kV) {
        backward_data(wp.data(), Ip, i0, d, J, acc);
        const size_t cb = std::min(kV, I - i0);
        for (size_t q = 0; q < nb; ++q) {
          const size_t e = (n0 + q) * p.in_stride + i0;
          float* o = din + e;
          const float* r = acc + q * kV;
          if (p.relu != 0) {  // in may be null without the mask
            if (half_in) widen_halves(in, e, cb, a16);
            const float* a = half_in ? a16 : in + e;
            if (cb == kV) mask(r, a, o);
            else
              for (size_t c = 0; c < cb; ++c) o[c] = !(a[c] > 0.f) ? 0.f : r[c];
          } else {
            std::copy(r, r + cb, o);
          }
        }
      }
    }
  }, 4);
}

void mlp_backward_weights(const MlpGradParams& p, const float* dout, const float* in, float* grad) {
  // Column i == I is the bias, whose input is 1 (d * 1 = d exactly, as in the shader). Each
  // chunk of kMlpGradChunk points is summed from zero into s, in slices of kN points: blocks of
  // kP outputs by kV inputs stay in registers over a slice and are carried in s from slice to
  // slice, so every weight sums the chunk's points in ascending order while a slice of the
  // inputs is reused from cache by all of a thread's outputs; then s is folded into grad.
  constexpr size_t kN = 64, kC = kMlpGradChunk;
  static_assert(kC % kN == 0, "slices tile a chunk");
  // fp16 input: each thread widens a slice's rows once (its kN x I inputs), for all its blocks.
  const size_t kP = kernels().points;
  const size_t I = p.in_dim, J = p.out_dim, Ip = round_up(I + 1, kV), Jp = round_up(J, kP);
  const bool half_in = p.half & kHalfIn;
  const auto block = kernels().weights;
  parallel_for(
      Jp / kP,
      [&](size_t b0, size_t b1) {
        std::vector<float> s((b1 - b0) * kP * Ip);
        std::vector<float> tail(kN * kV);                     // the last, partial block of columns of a slice
        std::vector<float> wide(half_in ? kN * I : 0);        // fp16: the slice's rows, widened
        for (size_t c0 = 0; c0 == 0 || c0 < p.n; c0 += kC) {  // n = 0: one empty chunk, a zero sum
          const size_t c1 = std::min(c0 + kC, size_t(p.n));
          std::fill(s.begin(), s.end(), 0.f);
          for (size_t n0 = c0; n0 < c1; n0 += kN) {
            const size_t nc = std::min(kN, c1 - n0);
            if (half_in)
              for (size_t n = 0; n < nc; ++n) widen_halves(in, (n0 + n) * p.in_stride, I, wide.data() + n * I);
            const float* rows = half_in ? wide.data() : in + n0 * p.in_stride;  // the slice's first row
            const size_t stride = half_in ? I : p.in_stride;
            for (size_t i0 = 0; i0 < Ip; i0 += kV) {
              const bool full = i0 + kV <= I;  // no bias or padding column in this block
              if (!full)
                for (size_t n = 0; n < nc; ++n)
                  for (size_t c = 0; c < kV; ++c) {
                    const size_t i = i0 + c;
                    tail[n * kV + c] = i < I ? rows[n * stride + i] : (i == I ? 1.f : 0.f);
                  }
              const float* a = full ? rows + i0 : tail.data();
              const size_t a_stride = full ? stride : kV;
              for (size_t b = b0; b < b1; ++b) {
                const size_t j0 = b * kP, jb = std::min(kP, J - j0);
                block(a, a_stride, dout + n0 * p.out_stride + j0, p.out_stride, jb, nc,
                      s.data() + (b - b0) * kP * Ip + i0, Ip);
              }
            }
          }
          const bool add = p.accumulate || c0 > 0;  // the first chunk starts the sum unless accumulating
          for (size_t b = b0; b < b1; ++b) {
            const size_t j0 = b * kP, jb = std::min(kP, J - j0);
            for (size_t q = 0; q < jb; ++q) {
              const size_t j = j0 + q;
              const float* sq = s.data() + ((b - b0) * kP + q) * Ip;
              float* gw = grad + j * I;
              float* gb = grad + J * I + j;
              if (add) {
                for (size_t i = 0; i < I; ++i) gw[i] = gw[i] + sq[i];
                *gb = *gb + sq[I];
              } else {
                std::copy(sq, sq + I, gw);
                *gb = sq[I];
              }
            }
          }
        }
      },
      1);
}

}  // namespace stinr::cpu_ref
