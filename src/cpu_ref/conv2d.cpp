// Mirrors shaders/conv2d.comp, conv2d_backward_data.comp and conv2d_backward_weights.comp (the
// order of Conv2dParams in ops/op_params.hpp): one output element at a time, its sum in the
// shaders' order, each product and sum rounded on its own. Threaded over output rows, input
// rows and weights, each loop over a row of outputs (or over the output channels) one vector loop.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/threads.hpp"
#include "cpu_ref/clones.hpp"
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

// The vector loops below (cpu_ref/clones.hpp): each lane is one output element (or one weight)
// doing its own sum in its own order.

// acc[i] = acc[i] + w * src[i], i < n.
STINR_VECTOR_CLONES void axpy(float* __restrict acc, const float* __restrict src, float w, int n) {
  for (int i = 0; i < n; ++i) acc[i] = acc[i] + w * src[i];
}
// acc[i] = acc[i] + w * src[2 i], i < n.
STINR_VECTOR_CLONES void axpy2(float* __restrict acc, const float* __restrict src, float w, int n) {
  for (int i = 0; i < n; ++i) acc[i] = acc[i] + w * src[2 * i];
}
// acc[2 i] = acc[2 i] + w * src[i], i < n (stride 2's backward pass: every other column).
STINR_VECTOR_CLONES void axpy_every2(float* __restrict acc, const float* __restrict src, float w, int n) {
  for (int i = 0; i < n; ++i) acc[2 * i] = acc[2 * i] + w * src[i];
}
// acc[c] = acc[c] + d[c] * v, c < n (the weight gradient: one lane per output channel).
STINR_VECTOR_CLONES void axpy_lanes(float* __restrict acc, const float* __restrict d, float v, int n) {
  for (int c = 0; c < n; ++c) acc[c] = acc[c] + d[c] * v;
}
STINR_VECTOR_CLONES void add_lanes(float* __restrict acc, const float* __restrict d, int n) {
  for (int c = 0; c < n; ++c) acc[c] = acc[c] + d[c];
}

// acc[i] = (((acc[i] + w[0] src[0][S i]) + w[1] src[1][S i]) + ...) over T taps: a row of
// outputs takes T of its terms, in their order, per load and store of the row.
template <int T, int S>
inline __attribute__((always_inline)) void fused_body(float* __restrict acc, int n, const float* const* src, const float* w) {
  const float* __restrict s[T];
  float wt[T];
  for (int t = 0; t < T; ++t) s[t] = src[t], wt[t] = w[t];
  // Blocks of 32 outputs: 32 independent sums in flight (a few vector registers), so the adds'
  // latency is hidden; each output still adds its taps in order.
  constexpr int B = 32;
  int i0 = 0;
  for (; i0 + B <= n; i0 += B) {
    float a[B];
    for (int j = 0; j < B; ++j) a[j] = acc[i0 + j];
    for (int t = 0; t < T; ++t)
      for (int j = 0; j < B; ++j) a[j] = a[j] + wt[t] * s[t][S * (i0 + j)];
    for (int j = 0; j < B; ++j) acc[i0 + j] = a[j];
  }
  for (int i = i0; i < n; ++i) {
    float a = acc[i];
    for (int t = 0; t < T; ++t) a = a + wt[t] * s[t][S * i];
    acc[i] = a;
  }
}
STINR_VECTOR_CLONES void fused9_s1(float* acc, int n, const float* const* src, const float* w) { fused_body<9, 1>(acc, n, src, w); }
STINR_VECTOR_CLONES void fused9_s2(float* acc, int n, const float* const* src, const float* w) { fused_body<9, 2>(acc, n, src, w); }
STINR_VECTOR_CLONES void fused8_s1(float* acc, int n, const float* const* src, const float* w) { fused_body<8, 1>(acc, n, src, w); }
STINR_VECTOR_CLONES void fused8_s2(float* acc, int n, const float* const* src, const float* w) { fused_body<8, 2>(acc, n, src, w); }
void fused(int T, int S, float* acc, int n, const float* const* src, const float* w) {
  if (n <= 0) return;
  if (T == 9) (S == 1 ? fused9_s1 : fused9_s2)(acc, n, src, w);
  else (S == 1 ? fused8_s1 : fused8_s2)(acc, n, src, w);
}

// acc[ox] += w * row[r(S ox + off)] for ox < OW: the reflected ends one by one, the columns
// inside the row as one vector loop.
void tap_row(float* acc, const float* row, float w, int OW, int S, int off, int W) {
  const int lo = std::min(OW, off < 0 ? (-off + S - 1) / S : 0);
  const int hi = W - 1 - off < 0 ? -1 : std::min(OW - 1, (W - 1 - off) / S);
  for (int ox = 0; ox < lo; ++ox) acc[ox] = acc[ox] + w * row[reflect(S * ox + off, W)];
  if (hi >= lo) {
    if (S == 1) axpy(acc + lo, row + lo + off, w, hi - lo + 1);
    else axpy2(acc + lo, row + S * lo + off, w, hi - lo + 1);
  }
  for (int ox = std::max(lo, hi + 1); ox < OW; ++ox) acc[ox] = acc[ox] + w * row[reflect(S * ox + off, W)];
}

}  // namespace

void conv2d(const Conv2dParams& p, const float* in, const float* weights, float* out) {
  const Geometry g(p);
  // Columns [c0, c1] read every tap inside the row (no reflection): there a 3x3 kernel's 9 taps,
  // or 8 input channels of a 1x1 one, go through in one pass (fused); the rest tap by tap.
  const int c0 = g.P == 0 ? 0 : std::min(g.OW, (g.P + g.S - 1) / g.S);
  const int c1 = std::min(g.OW - 1, (g.W - 1 - (g.K - 1 - g.P)) / g.S);
  parallel_for(size_t(p.cout) * g.OH, [&](size_t r0, size_t r1) {
    std::vector<float> acc(size_t(g.OW));
    const float* src[9];
    float w[9];
    for (size_t r = r0; r < r1; ++r) {
      const size_t co = r / g.OH;
      const int oy = int(r % g.OH);
      const float* wc = weights + co * g.taps;
      std::fill(acc.begin(), acc.end(), weights[p.cout * g.taps + co]);
      // Each output's sum over (ci, ky, kx) ascending, as the shader's; a row of outputs at a time.
      uint32_t ci = 0;
      while (ci < p.cin) {
        const int T = g.K == 3 ? 9 : (p.cin - ci >= 8 ? 8 : 0);
        if (T == 0) {  // the last few input channels of a 1x1 convolution, one by one
          const float* row = in + (size_t(ci) * g.H + size_t(g.S * oy)) * g.W;
          tap_row(acc.data(), row, wc[ci], g.OW, g.S, 0, g.W);
          ++ci;
          continue;
        }
        for (int t = 0; t < T; ++t) {  // tap t: (ky, kx) of a 3x3 kernel, input channel ci + t of a 1x1 one
          const int ky = g.K == 3 ? t / 3 : 0, kx = g.K == 3 ? t % 3 : 0, c = g.K == 3 ? int(ci) : int(ci) + t;
          const float* row = in + (size_t(c) * g.H + size_t(reflect(g.S * oy + ky - g.P, g.H))) * g.W;
          src[t] = row + g.S * c0 + kx - g.P;
          w[t] = wc[(size_t(c) * g.K + ky) * g.K + kx];
        }
        fused(T, g.S, acc.data() + c0, c1 - c0 + 1, src, w);
        for (int ox = 0; ox < g.OW; ox = ox + 1 == c0 && c1 >= c0 ? c1 + 1 : ox + 1) {
          if (ox >= c0 && ox <= c1) continue;  // only when c0 is 0
          float a = acc[size_t(ox)];
          for (int t = 0; t < T; ++t) {
            const int ky = g.K == 3 ? t / 3 : 0, kx = g.K == 3 ? t % 3 : 0, c = g.K == 3 ? int(ci) : int(ci) + t;
            const float* row = in + (size_t(c) * g.H + size_t(reflect(g.S * oy + ky - g.P, g.H))) * g.W;
            a = a + w[t] * row[reflect(g.S * ox + kx - g.P, g.W)];
          }
          acc[size_t(ox)] = a;
        }
        ci += g.K == 3 ? 1 : uint32_t(T);
      }
      std::copy(acc.begin(), acc.end(), out + r * g.OW);
    }
  }, 1);
}

void conv2d_backward_data(const Conv2dParams& p, const float* dout, const float* weights, float* din) {
  const Geometry g(p);
  const int hi_y = (g.OH - 1) * g.S + g.K - 1 - g.P, hi_x = (g.OW - 1) * g.S + g.K - 1 - g.P;
  // Columns [m0, m1] have one padded source, themselves: there each term is a plain tap and a
  // row of them is one loop; the others (the reflected borders) go term by term. Either way an
  // element's terms come in the order (co, ky, kx, row source, column source).
  int rxs[3];
  int m0 = 0;
  while (m0 < g.W && !(sources(m0, g.W, g.P, hi_x, rxs) == 1 && rxs[0] == m0 && m0 > 0)) ++m0;
  if (g.P == 0) m0 = 0;
  int m1 = m0 - 1;
  while (m1 + 1 < g.W && sources(m1 + 1, g.W, g.P, hi_x, rxs) == 1) ++m1;
  struct Border {
    int x, n, rx[3];
  };
  std::vector<Border> border;
  for (int x = 0; x < g.W; ++x)
    if (x < m0 || x > m1) {
      Border b{x, 0, {0, 0, 0}};
      b.n = sources(x, g.W, g.P, hi_x, b.rx);
      border.push_back(b);
    }
  parallel_for(size_t(p.cin) * g.H, [&](size_t r0, size_t r1) {
    std::vector<float> acc(size_t(g.W));
    for (size_t r = r0; r < r1; ++r) {
      const size_t ci = r / g.H;
      const int y = int(r % g.H);
      int ry[3];
      const int ny = sources(y, g.H, g.P, hi_y, ry);
      std::fill(acc.begin(), acc.end(), 0.f);
      // Stride 1, 3x3, a row with one source: the 9 taps of a middle column [f0, f1] (every tap
      // inside dout) go in one pass; every other column tap by tap. Each element's terms keep the
      // order (co, ky, kx, row source, column source) either way.
      const bool rowfuse = g.S == 1 && g.K == 3 && ny == 1 && ry[0] + g.P - (g.K - 1) >= 0 && ry[0] + g.P < g.OH;
      const int f0 = rowfuse ? std::max(m0, g.K - 1 - g.P) : 1, f1 = rowfuse ? std::min(m1, g.OW - 1 - g.P) : 0;
      const float* src[9];
      float w9[9];
      for (uint32_t co = 0; co < p.cout; ++co) {
        const float* d = dout + size_t(co) * g.OH * g.OW;
        if (f1 >= f0) {
          for (int t = 0; t < 9; ++t) {
            const int ky = t / 3, kx = t % 3;
            src[t] = d + size_t(ry[0] + g.P - ky) * g.OW + (f0 + g.P - kx);
            w9[t] = weights[co * g.taps + (ci * g.K + ky) * g.K + kx];
          }
          fused(9, 1, acc.data() + f0, f1 - f0 + 1, src, w9);
        }
        for (int ky = 0; ky < g.K; ++ky)
          for (int kx = 0; kx < g.K; ++kx) {
            const float wv = weights[co * g.taps + (ci * g.K + ky) * g.K + kx];
            for (int a = 0; a < ny; ++a) {
              const int ty = ry[a] + g.P - ky;
              if (ty < 0 || ty % g.S != 0 || ty / g.S >= g.OH) continue;
              const float* drow = d + size_t(ty / g.S) * g.OW;
              // The middle: x + P - kx = S ox, 0 <= ox < OW (less [f0, f1] when fused).
              const int off = g.P - kx;
              const int x0 = std::max(m0, -off), x1 = std::min(m1, (g.OW - 1) * g.S - off);
              for (auto [lo, hi] : {std::pair{x0, f1 >= f0 ? std::min(x1, f0 - 1) : x1}, std::pair{f1 >= f0 ? std::max(x0, f1 + 1) : x1 + 1, x1}}) {
                if (g.S == 1) {
                  if (hi >= lo) axpy(acc.data() + lo, drow + lo + off, wv, hi - lo + 1);
                } else {
                  if (((lo + off) & 1) != 0) ++lo;
                  if (hi >= lo) axpy_every2(acc.data() + lo, drow + (lo + off) / 2, wv, (hi - lo) / 2 + 1);
                }
              }
              for (const Border& bx : border)
                for (int b = 0; b < bx.n; ++b) {
                  const int tx = bx.rx[b] + g.P - kx;
                  if (tx < 0 || tx % g.S != 0 || tx / g.S >= g.OW) continue;
                  acc[size_t(bx.x)] = acc[size_t(bx.x)] + wv * drow[tx / g.S];
                }
            }
          }
      }
      std::copy(acc.begin(), acc.end(), din + r * g.W);
    }
  }, 1);
}

void conv2d_backward_weights(const Conv2dParams& p, const float* dout, const float* in, float* grad) {
  const Geometry g(p);
  const size_t nw = p.cout * g.taps, npix = size_t(g.OH) * g.OW;
  const int rows = int(p.grad_rows()), CO = int(p.cout);
  // dout pixel-major (dT[pixel][co]), so one vector lane per output channel: every weight's
  // sum still runs over its chunk's pixels in row-major order.
  std::vector<float> dT(npix * p.cout);
  parallel_for(p.cout, [&](size_t c0, size_t c1) {
    for (size_t co = c0; co < c1; ++co)
      for (size_t i = 0; i < npix; ++i) dT[i * p.cout + co] = dout[co * npix + i];
  }, 1);
  // Tasks: each (ci, ky, kx) for all co at once, then the biases.
  parallel_for(g.taps + 1, [&](size_t t0, size_t t1) {
    std::vector<float> total(p.cout), part(p.cout);
    for (size_t t = t0; t < t1; ++t) {
      const bool bias = t == g.taps;
      const size_t ci = t / (g.K * g.K);
      const int ky = int(t / g.K % g.K), kx = int(t % g.K);
      for (int co = 0; co < CO; ++co) total[size_t(co)] = p.accumulate ? grad[bias ? nw + co : co * g.taps + t] : 0.f;
      for (int r0 = 0; r0 < g.OH; r0 += rows) {
        const int r1 = std::min(r0 + rows, g.OH);
        std::fill(part.begin(), part.end(), 0.f);
        for (int oy = r0; oy < r1; ++oy) {
          const float* d = dT.data() + size_t(oy) * g.OW * p.cout;
          if (bias) {
            for (int ox = 0; ox < g.OW; ++ox) add_lanes(part.data(), d + size_t(ox) * p.cout, CO);
            continue;
          }
          const float* row = in + (ci * g.H + size_t(reflect(g.S * oy + ky - g.P, g.H))) * g.W;
          for (int ox = 0; ox < g.OW; ++ox) axpy_lanes(part.data(), d + size_t(ox) * p.cout, row[reflect(g.S * ox + kx - g.P, g.W)], CO);
        }
        for (int co = 0; co < CO; ++co)
          total[size_t(co)] = r0 == 0 && !p.accumulate ? part[size_t(co)] : total[size_t(co)] + part[size_t(co)];
      }
      for (int co = 0; co < CO; ++co) grad[bias ? nw + co : co * g.taps + t] = total[size_t(co)];
    }
  }, 1);
}

}  // namespace stinr::cpu_ref
