// Mirrors shaders/mlp_forward.comp, mlp_backward_data.comp and mlp_backward_weights.comp: every
// output element is the same sum in the same ascending order, each product and sum rounded on
// its own. The loops are arranged for the CPU (blocks of points or outputs, contiguous inner
// loops the compiler vectorises across elements) without changing any element's order.
#include <algorithm>
#include <vector>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

namespace {
// Register blocks: kP points (or outputs) times kV consecutive elements, accumulated over the
// whole sum before they are stored; the kV loop is what the compiler vectorises.
constexpr size_t kP = 4, kV = 8;
size_t round_up(size_t v, size_t m) { return (v + m - 1) / m * m; }
// Two 4-float vectors per block row: element-wise IEEE products and sums, so each lane is the
// scalar operation (no reassociation, and -ffp-contract=off keeps them unfused).
typedef float v4 __attribute__((vector_size(16)));
inline v4 load4(const float* p) {
  v4 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
}  // namespace

void mlp_forward(const MlpParams& p, const float* in, const float* weights, float* out) {
  const size_t I = p.in_dim, J = p.out_dim, Jp = round_up(J, kV);
  const float* bias = weights + I * J;
  // W transposed and padded with zero columns: row i holds W[.][i], contiguous over j.
  std::vector<float> wt(I * Jp, 0.f), bp(Jp, 0.f), zero(I, 0.f);
  for (size_t j = 0; j < J; ++j)
    for (size_t i = 0; i < I; ++i) wt[i * Jp + j] = weights[j * I + i];
  std::copy(bias, bias + J, bp.begin());
  parallel_for((size_t(p.n) + kP - 1) / kP, [&](size_t b0, size_t b1) {
    for (size_t b = b0; b < b1; ++b) {
      const size_t n0 = b * kP, nb = std::min(kP, size_t(p.n) - n0);
      const float* x[kP];
      for (size_t q = 0; q < kP; ++q) x[q] = q < nb ? in + (n0 + q) * p.in_stride : zero.data();
      for (size_t j0 = 0; j0 < Jp; j0 += kV) {
        v4 lo[kP], hi[kP];
        for (size_t q = 0; q < kP; ++q) lo[q] = load4(&bp[j0]), hi[q] = load4(&bp[j0 + 4]);
        for (size_t i = 0; i < I; ++i) {
          const float* w = wt.data() + i * Jp + j0;
          const v4 wl = load4(w), wh = load4(w + 4);
          for (size_t q = 0; q < kP; ++q) {
            const float xv = x[q][i];
            lo[q] = lo[q] + wl * xv;
            hi[q] = hi[q] + wh * xv;
          }
        }
        const size_t cb = std::min(kV, J - j0);
        for (size_t q = 0; q < nb; ++q) {
          float acc[kV];
          __builtin_memcpy(acc, &lo[q], 16);
          __builtin_memcpy(acc + 4, &hi[q], 16);
          float* o = out + (n0 + q) * p.out_stride + j0;
          for (size_t c = 0; c < cb; ++c) o[c] = p.relu && !(acc[c] > 0.f) ? 0.f : acc[c];
        }
      }
    }
  }, 4);
}

void mlp_backward_data(const MlpParams& p, const float* dout, const float* weights, const float* in, float* din) {
  const size_t I = p.in_dim, J = p.out_dim, Ip = round_up(I, kV);
  // W padded with zero columns: row j holds W[j][.], contiguous over i.
  std::vector<float> wp(J * Ip, 0.f), zero(J, 0.f);
  for (size_t j = 0; j < J; ++j) std::copy(weights + j * I, weights + (j + 1) * I, wp.begin() + long(j * Ip));
  parallel_for((size_t(p.n) + kP - 1) / kP, [&](size_t b0, size_t b1) {
    for (size_t b = b0; b < b1; ++b) {
      const size_t n0 = b * kP, nb = std::min(kP, size_t(p.n) - n0);
      const float* d[kP];
      for (size_t q = 0; q < kP; ++q) d[q] = q < nb ? dout + (n0 + q) * p.out_stride : zero.data();
      for (size_t i0 = 0; i0 < Ip; i0 += kV) {
        v4 lo[kP] = {}, hi[kP] = {};
        for (size_t j = 0; j < J; ++j) {
          const float* w = wp.data() + j * Ip + i0;
          const v4 wl = load4(w), wh = load4(w + 4);
          for (size_t q = 0; q < kP; ++q) {
            const float dv = d[q][j];
            lo[q] = lo[q] + wl * dv;
            hi[q] = hi[q] + wh * dv;
          }
        }
        float acc[kP][kV];
        for (size_t q = 0; q < kP; ++q) __builtin_memcpy(acc[q], &lo[q], 16), __builtin_memcpy(acc[q] + 4, &hi[q], 16);
        const size_t cb = std::min(kV, I - i0);
        for (size_t q = 0; q < nb; ++q) {
          float* o = din + (n0 + q) * p.in_stride + i0;
          if (p.relu != 0) {  // in may be null without the mask
            const float* a = in + (n0 + q) * p.in_stride + i0;
            for (size_t c = 0; c < cb; ++c) o[c] = !(a[c] > 0.f) ? 0.f : acc[q][c];
          } else {
            for (size_t c = 0; c < cb; ++c) o[c] = acc[q][c];
          }
        }
      }
    }
  }, 4);
}

// The fused ops, layer by layer through the per-layer loops above: every element is the same
// sum, in the same order, as in shaders/mlp_fused_forward.comp and mlp_fused_backward.comp.
void mlp_fused_forward(const MlpFusedParams& p, const float* in, const float* weights, float* acts) {
  const float* x = in;
  for (uint32_t l = 0; l <= p.depth; ++l) {
    float* out = acts + p.act_offset(l);
    mlp_forward(p.layer(l), x, weights + p.weight_offset(l), out);
    x = out;
  }
}

void mlp_fused_backward(const MlpFusedParams& p, const float* weights, const float* acts, float* deltas, float* din) {
  for (uint32_t l = p.depth + 1; l-- > 0;) {
    MlpParams lp = p.layer(l);
    lp.relu = l > 0 ? 1u : 0u;  // mask by the ReLU of the layer below, if any
    const float* below = l > 0 ? acts + p.act_offset(l - 1) : nullptr;
    float* d = l > 0 ? deltas + p.act_offset(l - 1) : din;
    mlp_backward_data(lp, deltas + p.act_offset(l), weights + p.weight_offset(l), below, d);
  }
}

void mlp_backward_weights(const MlpGradParams& p, const float* dout, const float* in, float* grad) {
  // Column i == I is the bias, whose input is 1 (d * 1 = d exactly, as in the shader). Blocks
  // of kP outputs by kV inputs stay in registers over the whole batch.
  const size_t I = p.in_dim, J = p.out_dim, Ip = round_up(I + 1, kV), Jp = round_up(J, kP);
  parallel_for(Jp / kP, [&](size_t b0, size_t b1) {
    std::vector<float> s(kP * Ip);
    for (size_t b = b0; b < b1; ++b) {
      const size_t j0 = b * kP, jb = std::min(kP, J - j0);
      for (size_t i0 = 0; i0 < Ip; i0 += kV) {
        v4 lo[kP] = {}, hi[kP] = {};
        const bool full = i0 + kV <= I;  // no bias or padding column in this block
        for (size_t n = 0; n < p.n; ++n) {
          const float* row = in + n * p.in_stride;
          v4 al, ah;
          if (full) {
            al = load4(row + i0), ah = load4(row + i0 + 4);
          } else {
            float av[kV];
            for (size_t c = 0; c < kV; ++c) {
              const size_t i = i0 + c;
              av[c] = i < I ? row[i] : (i == I ? 1.f : 0.f);
            }
            al = load4(av), ah = load4(av + 4);
          }
          const float* d = dout + n * p.out_stride + j0;
          for (size_t q = 0; q < kP; ++q) {
            const float dv = q < jb ? d[q] : 0.f;
            lo[q] = lo[q] + dv * al;
            hi[q] = hi[q] + dv * ah;
          }
        }
        for (size_t q = 0; q < kP; ++q)
          __builtin_memcpy(&s[q * Ip + i0], &lo[q], 16), __builtin_memcpy(&s[q * Ip + i0 + 4], &hi[q], 16);
      }
      for (size_t q = 0; q < jb; ++q) {
        const size_t j = j0 + q;
        const float* sq = s.data() + q * Ip;
        float* gw = grad + j * I;
        float* gb = grad + J * I + j;
        if (p.accumulate) {
          for (size_t i = 0; i < I; ++i) gw[i] = gw[i] + sq[i];
          *gb = *gb + sq[I];
        } else {
          std::copy(sq, sq + I, gw);
          *gb = sq[I];
        }
      }
    }
  }, 1);
}

}  // namespace stinr::cpu_ref
