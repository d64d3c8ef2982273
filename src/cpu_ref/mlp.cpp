// Mirrors shaders/mlp_forward.comp, mlp_backward_data.comp and mlp_backward_weights.comp: every
// output element is the same sum in the same ascending order, each product and sum rounded on
// its own. The loops are arranged for the CPU (blocks of points or outputs, contiguous inner
// loops the compiler vectorises across elements) without changing any element's order.
#include <algorithm>
#include <vector>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void mlp_forward(const MlpParams& p, const float* in, const float* weights, float* out) {
  const size_t I = p.in_dim, J = p.out_dim;
  const float* bias = weights + I * J;
  std::vector<float> wt(I * J);  // W transposed: row i holds W[.][i], contiguous over j
  for (size_t j = 0; j < J; ++j)
    for (size_t i = 0; i < I; ++i) wt[i * J + j] = weights[j * I + i];
  constexpr size_t kBlock = 4;  // points sharing each row of wt
  parallel_for((size_t(p.n) + kBlock - 1) / kBlock, [&](size_t b0, size_t b1) {
    std::vector<float> acc(kBlock * J);
    for (size_t b = b0; b < b1; ++b) {
      const size_t n0 = b * kBlock, nb = std::min(kBlock, size_t(p.n) - n0);
      for (size_t q = 0; q < nb; ++q) std::copy(bias, bias + J, acc.begin() + long(q * J));
      for (size_t i = 0; i < I; ++i) {
        const float* w = wt.data() + i * J;
        for (size_t q = 0; q < nb; ++q) {
          const float x = in[(n0 + q) * p.in_stride + i];
          float* a = acc.data() + q * J;
          for (size_t j = 0; j < J; ++j) a[j] = a[j] + w[j] * x;
        }
      }
      for (size_t q = 0; q < nb; ++q) {
        float* o = out + (n0 + q) * p.out_stride;
        const float* a = acc.data() + q * J;
        if (p.relu)
          for (size_t j = 0; j < J; ++j) o[j] = a[j] > 0.f ? a[j] : 0.f;
        else
          std::copy(a, a + J, o);
      }
    }
  }, 8);
}

void mlp_backward_data(const MlpParams& p, const float* dout, const float* weights, const float* in, float* din) {
  const size_t I = p.in_dim, J = p.out_dim;
  parallel_for(p.n, [&](size_t n0, size_t n1) {
    std::vector<float> acc(I);
    for (size_t n = n0; n < n1; ++n) {
      std::fill(acc.begin(), acc.end(), 0.f);
      const float* d = dout + n * p.out_stride;
      for (size_t j = 0; j < J; ++j) {
        const float dj = d[j];
        const float* w = weights + j * I;
        for (size_t i = 0; i < I; ++i) acc[i] = acc[i] + w[i] * dj;
      }
      const float* a = p.relu != 0 ? in + n * p.in_stride : nullptr;  // in may be null without the mask
      float* o = din + n * p.in_stride;
      for (size_t i = 0; i < I; ++i) o[i] = (p.relu != 0 && !(a[i] > 0.f)) ? 0.f : acc[i];
    }
  }, 32);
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
  const size_t I = p.in_dim, J = p.out_dim;
  constexpr size_t kBlock = 8;  // outputs sharing each pass over the input activations
  parallel_for((J + kBlock - 1) / kBlock, [&](size_t b0, size_t b1) {
    std::vector<float> acc(kBlock * (I + 1));
    for (size_t b = b0; b < b1; ++b) {
      const size_t j0 = b * kBlock, jb = std::min(kBlock, J - j0);
      std::fill(acc.begin(), acc.end(), 0.f);
      for (size_t n = 0; n < p.n; ++n) {
        const float* a = in + n * p.in_stride;
        const float* d = dout + n * p.out_stride + j0;
        for (size_t q = 0; q < jb; ++q) {
          const float dj = d[q];
          float* s = acc.data() + q * (I + 1);
          for (size_t i = 0; i < I; ++i) s[i] = s[i] + dj * a[i];
          s[I] = s[I] + dj;
        }
      }
      for (size_t q = 0; q < jb; ++q) {
        const size_t j = j0 + q;
        const float* s = acc.data() + q * (I + 1);
        float* gw = grad + j * I;
        float* gb = grad + J * I + j;
        if (p.accumulate) {
          for (size_t i = 0; i < I; ++i) gw[i] = gw[i] + s[i];
          *gb = *gb + s[I];
        } else {
          std::copy(s, s + I, gw);
          *gb = s[I];
        }
      }
    }
  }, 1);
}

}  // namespace stinr::cpu_ref
