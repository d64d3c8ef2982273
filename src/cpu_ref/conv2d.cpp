// Mirrors shaders/conv2d.comp, conv2d_backward_data.comp and conv2d_backward_weights.comp (the
// order of Conv2dParams in ops/op_params.hpp): one output element at a time, its sum in the
// shaders' order, each product and sum rounded on its own. Threaded over output rows, input
// rows and weights; not yet blocked for the vector unit (the MLP kernels' habits are next).
#include <algorithm>
#include <cstdint>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {
namespace {

// Reflection padding: -1 -> 1, n -> n - 2 (k <= 3, so one reflection suffices).
int reflect(int i, int n) { return i < 0 ? -i : (i >= n ? 2 * (n - 1) - i : i); }

// The padded positions that reflect onto y in a line of n, ascending, among those the taps
// reach ([-pad, hi]): y itself, -y and 2 (n - 1) - y. At most 3.
int sources(int y, int n, int pad, int hi, int* r) {
  int c = 0;
  if (y > 0 && y <= pad) r[c++] = -y;
  r[c++] = y;
  if (y < n - 1 && 2 * (n - 1) - y <= hi) r[c++] = 2 * (n - 1) - y;
  return c;
}

struct Geometry {
  int H, W, K, S, P, OH, OW;
  size_t taps;  // weights per output channel, without the bias
  explicit Geometry(const Conv2dParams& p)
      : H(int(p.h)), W(int(p.w)), K(int(p.k)), S(int(p.stride)), P(int(p.pad())), OH(int(p.oh())), OW(int(p.ow())),
        taps(size_t(p.cin) * p.k * p.k) {}
};

}  // namespace

void conv2d(const Conv2dParams& p, const float* in, const float* weights, float* out) {
  const Geometry g(p);
  parallel_for(size_t(p.cout) * g.OH, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t co = r / g.OH;
      const int oy = int(r % g.OH);
      const float* wc = weights + co * g.taps;
      for (int ox = 0; ox < g.OW; ++ox) {
        float acc = weights[p.cout * g.taps + co];
        for (uint32_t ci = 0; ci < p.cin; ++ci) {
          const float* plane = in + size_t(ci) * g.H * g.W;
          for (int ky = 0; ky < g.K; ++ky) {
            const float* row = plane + size_t(reflect(g.S * oy + ky - g.P, g.H)) * g.W;
            for (int kx = 0; kx < g.K; ++kx)
              acc = acc + wc[(size_t(ci) * g.K + ky) * g.K + kx] * row[reflect(g.S * ox + kx - g.P, g.W)];
          }
        }
        out[r * g.OW + ox] = acc;
      }
    }
  }, 1);
}

void conv2d_backward_data(const Conv2dParams& p, const float* dout, const float* weights, float* din) {
  const Geometry g(p);
  const int hi_y = (g.OH - 1) * g.S + g.K - 1 - g.P, hi_x = (g.OW - 1) * g.S + g.K - 1 - g.P;
  parallel_for(size_t(p.cin) * g.H, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t ci = r / g.H;
      const int y = int(r % g.H);
      int ry[3], rx[3];
      const int ny = sources(y, g.H, g.P, hi_y, ry);
      for (int x = 0; x < g.W; ++x) {
        const int nx = sources(x, g.W, g.P, hi_x, rx);
        float acc = 0.f;
        for (uint32_t co = 0; co < p.cout; ++co) {
          const float* d = dout + size_t(co) * g.OH * g.OW;
          for (int ky = 0; ky < g.K; ++ky)
            for (int kx = 0; kx < g.K; ++kx) {
              const float wv = weights[co * g.taps + (ci * g.K + ky) * g.K + kx];
              for (int a = 0; a < ny; ++a) {
                const int ty = ry[a] + g.P - ky;
                if (ty < 0 || ty % g.S != 0 || ty / g.S >= g.OH) continue;
                for (int b = 0; b < nx; ++b) {
                  const int tx = rx[b] + g.P - kx;
                  if (tx < 0 || tx % g.S != 0 || tx / g.S >= g.OW) continue;
                  acc = acc + wv * d[size_t(ty / g.S) * g.OW + tx / g.S];
                }
              }
            }
        }
        din[r * g.W + x] = acc;
      }
    }
  }, 1);
}

void conv2d_backward_weights(const Conv2dParams& p, const float* dout, const float* in, float* grad) {
  const Geometry g(p);
  const size_t nw = p.cout * g.taps;  // then cout biases
  const int rows = int(p.grad_rows());
  parallel_for(p.weights(), [&](size_t t0, size_t t1) {
    for (size_t t = t0; t < t1; ++t) {
      float total = p.accumulate ? grad[t] : 0.f;
      for (int r0 = 0; r0 < g.OH; r0 += rows) {
        const int r1 = std::min(r0 + rows, g.OH);
        float acc = 0.f;
        if (t < nw) {
          const size_t co = t / g.taps, rem = t % g.taps, ci = rem / (g.K * g.K);
          const int ky = int(rem / g.K % g.K), kx = int(rem % g.K);
          const float* d = dout + co * g.OH * g.OW;
          const float* plane = in + ci * g.H * g.W;
          for (int oy = r0; oy < r1; ++oy) {
            const float* row = plane + size_t(reflect(g.S * oy + ky - g.P, g.H)) * g.W;
            for (int ox = 0; ox < g.OW; ++ox) acc = acc + d[size_t(oy) * g.OW + ox] * row[reflect(g.S * ox + kx - g.P, g.W)];
          }
        } else {
          const float* d = dout + (t - nw) * g.OH * g.OW;
          for (size_t i = size_t(r0) * g.OW; i < size_t(r1) * g.OW; ++i) acc = acc + d[i];
        }
        total = r0 == 0 && !p.accumulate ? acc : total + acc;
      }
      grad[t] = total;
    }
  }, 16);
}

}  // namespace stinr::cpu_ref
