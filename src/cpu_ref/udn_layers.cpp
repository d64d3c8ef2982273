// Mirrors shaders/batch_norm*.comp, shaders/leaky_relu*.comp and shaders/upsample2x*.comp (the untrained network's
// layers, issue 13; the order of BatchNormParams, LeakyReluParams and UpsampleParams in ops/op_params.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {
namespace {

// Output index Y of an axis of n sources: its two (source, weight) taps (shaders/common/upsample.glsl).
void taps(int Y, int n, int src[2], float wt[2]) {
  const int y = Y / 2;
  if (Y % 2 == 0) {
    src[0] = std::max(y - 1, 0), src[1] = y, wt[0] = 0.25f, wt[1] = 0.75f;
  } else {
    src[0] = y, src[1] = std::min(y + 1, n - 1), wt[0] = 0.75f, wt[1] = 0.25f;
  }
}

// The outputs of an axis that read source y, and their weights: outputs 2y - 1 .. 2y + 2
// ascending, each tap that names y in tap order. At most 6.
int readers(int y, int n, int out[6], float wt[6]) {
  int c = 0;
  for (int Y = 2 * y - 1; Y <= 2 * y + 2; ++Y) {
    if (Y < 0 || Y >= 2 * n) continue;
    int s[2];
    float w[2];
    taps(Y, n, s, w);
    for (int a = 0; a < 2; ++a)
      if (s[a] == y) out[c] = Y, wt[c++] = w[a];
  }
  return c;
}

}  // namespace

void leaky_relu(const LeakyReluParams& p, const float* x, float* y) {
  parallel_for(p.n, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) y[i] = x[i] > 0.f ? x[i] : p.slope * x[i];
  }, 4096);
}

void leaky_relu_backward(const LeakyReluParams& p, const float* x, const float* dy, float* dx) {
  parallel_for(p.n, [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) dx[i] = x[i] > 0.f ? dy[i] : p.slope * dy[i];
  }, 4096);
}

// A channel's sum as the shaders form it (shaders/common/batch_norm.glsl): 256 chunks of
// ceil(n / 256) values, each summed in ascending order, then the chunk sums in ascending order.
constexpr size_t kBnChunks = 256;

template <class Term>
float bn_sum(size_t n, const Term& term) {
  const size_t len = (n + kBnChunks - 1) / kBnChunks;
  float total = 0.f;
  for (size_t j = 0; j < kBnChunks; ++j) {
    const size_t i0 = std::min(j * len, n), i1 = std::min(i0 + len, n);
    float s = 0.f;
    for (size_t i = i0; i < i1; ++i) s = s + term(i);
    total = total + s;
  }
  return total;
}

// body(c) for every channel, the channels spread over the threads.
template <class Body>
void per_channel(const BatchNormParams& p, const Body& body) {
  parallel_for(p.channels, [&](size_t c0, size_t c1) {
    for (size_t c = c0; c < c1; ++c) body(c);
  }, 1);
}

void batch_norm(const BatchNormParams& p, const float* x, const float* affine, float* y, float* stats) {
  const size_t n = p.n;
  const float fn = float(p.n);
  per_channel(p, [&](size_t c) {
    const float* xc = x + c * n;
    const float mean = bn_sum(n, [&](size_t i) { return xc[i]; }) / fn;
    const float var = bn_sum(n, [&](size_t i) {
      const float d = xc[i] - mean;
      return d * d;
    }) / fn;
    const float inv = 1.f / std::sqrt(var + p.eps);
    const float gamma = affine[c], beta = affine[p.channels + c];
    float* yc = y + c * n;
    for (size_t i = 0; i < n; ++i) {
      const float xh = (xc[i] - mean) * inv;
      yc[i] = gamma * xh + beta;
    }
    stats[c] = mean;
    stats[p.channels + c] = inv;
    stats[2 * size_t(p.channels) + c] = (gamma * inv) / fn;
  });
}

void batch_norm_backward(const BatchNormParams& p, const float* x, const float* stats, float* grad, float* dy) {
  const size_t n = p.n;
  const float fn = float(p.n);
  per_channel(p, [&](size_t c) {
    const float* xc = x + c * n;
    float* dc = dy + c * n;
    const float mean = stats[c], inv = stats[p.channels + c], g = stats[2 * size_t(p.channels) + c];
    const float sx = bn_sum(n, [&](size_t i) {
      const float xh = (xc[i] - mean) * inv;
      return dc[i] * xh;
    });
    const float sd = bn_sum(n, [&](size_t i) { return dc[i]; });
    grad[c] = sx;
    grad[p.channels + c] = sd;
    for (size_t i = 0; i < n; ++i) {
      const float xh = (xc[i] - mean) * inv;
      dc[i] = g * ((fn * dc[i] - sd) - xh * sx);
    }
  });
}

void upsample2x(const UpsampleParams& p, const float* in, float* out) {
  const int H = int(p.h), W = int(p.w);
  parallel_for(size_t(p.planes) * 2 * H, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t c = r / (2 * H);
      const int Y = int(r % (2 * H));
      int sy[2], sx[2];
      float wy[2], wx[2];
      taps(Y, H, sy, wy);
      const float* plane = in + c * H * W;
      for (int X = 0; X < 2 * W; ++X) {
        taps(X, W, sx, wx);
        float acc = 0.f;
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) acc = acc + (wy[a] * wx[b]) * plane[size_t(sy[a]) * W + sx[b]];
        out[r * 2 * W + X] = acc;
      }
    }
  }, 4);
}

void upsample2x_backward(const UpsampleParams& p, const float* dout, float* din) {
  const int H = int(p.h), W = int(p.w);
  parallel_for(size_t(p.planes) * H, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t c = r / H;
      const int y = int(r % H);
      int oy[6], ox[6];
      float wy[6], wx[6];
      const int ny = readers(y, H, oy, wy);
      const float* plane = dout + c * 4 * H * W;
      for (int x = 0; x < W; ++x) {
        const int nx = readers(x, W, ox, wx);
        float acc = 0.f;
        for (int a = 0; a < ny; ++a)
          for (int b = 0; b < nx; ++b) acc = acc + (wy[a] * wx[b]) * plane[size_t(oy[a]) * 2 * W + ox[b]];
        din[r * W + x] = acc;
      }
    }
  }, 4);
}

}  // namespace stinr::cpu_ref
