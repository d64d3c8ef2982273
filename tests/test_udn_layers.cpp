// The untrained network's layers (issue 13) against independent formulations: the convolution
// against the input padded by reflection first (as numpy.pad(mode="reflect")) and a plain
// strided correlation in double, its adjoint identity and the shapes it refuses; the x2
// upsampling against PyTorch's bilinear formula (align_corners = False) in double.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "cpu_ref/ops.hpp"
#include "helpers.hpp"

using namespace stinr;

namespace {

// out in double, from an explicitly padded copy of in.
std::vector<double> reference(const Conv2dParams& p, const std::vector<float>& in, const std::vector<float>& w) {
  const int H = int(p.h), W = int(p.w), K = int(p.k), P = K / 2, S = int(p.stride);
  const int PH = H + 2 * P, PW = W + 2 * P;
  auto mirror = [](int i, int n) { return i < 0 ? -i : i >= n ? 2 * n - 2 - i : i; };
  std::vector<double> padded(size_t(p.cin) * PH * PW);
  for (uint32_t c = 0; c < p.cin; ++c)
    for (int y = 0; y < PH; ++y)
      for (int x = 0; x < PW; ++x)
        padded[(size_t(c) * PH + y) * PW + x] = in[(size_t(c) * H + mirror(y - P, H)) * W + mirror(x - P, W)];
  const int OH = int(p.oh()), OW = int(p.ow());
  const size_t taps = size_t(p.cin) * K * K;
  std::vector<double> out(p.out_size());
  for (uint32_t co = 0; co < p.cout; ++co)
    for (int oy = 0; oy < OH; ++oy)
      for (int ox = 0; ox < OW; ++ox) {
        double s = w[p.cout * taps + co];
        for (uint32_t ci = 0; ci < p.cin; ++ci)
          for (int ky = 0; ky < K; ++ky)
            for (int kx = 0; kx < K; ++kx)
              s += double(w[co * taps + (ci * K + ky) * K + kx]) * padded[(size_t(ci) * PH + S * oy + ky) * PW + S * ox + kx];
        out[(size_t(co) * OH + oy) * OW + ox] = s;
      }
  return out;
}

std::vector<float> random(size_t n, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> v(n);
  for (auto& x : v) x = rng.uniform(-1.f, 1.f);
  return v;
}

}  // namespace

TEST_CASE("conv2d: reflection padding and stride as numpy.pad(mode='reflect') then a strided correlation") {
  for (const Conv2dParams& p : {Conv2dParams{3, 4, 7, 9, 3, 1, 0}, Conv2dParams{2, 3, 8, 5, 3, 2, 0}, Conv2dParams{2, 2, 9, 7, 3, 2, 0},
                                Conv2dParams{4, 2, 5, 6, 1, 2, 0}, Conv2dParams{1, 1, 2, 2, 3, 1, 0}, Conv2dParams{1, 2, 3, 2, 3, 2, 0}}) {
    CAPTURE(p.h);
    CAPTURE(p.w);
    CAPTURE(p.k);
    CAPTURE(p.stride);
    const std::vector<float> in = random(p.in_size(), 1), w = random(p.weights(), 2);
    std::vector<float> out(p.out_size());
    cpu_ref::conv2d(p, in.data(), w.data(), out.data());
    const std::vector<double> ref = reference(p, in, w);
    double err = 0, mx = 0;
    for (size_t i = 0; i < out.size(); ++i) {
      err = std::max(err, std::fabs(out[i] - ref[i]));
      mx = std::max(mx, std::fabs(ref[i]));
    }
    CHECK(err <= 1e-5 * mx);
  }
}

TEST_CASE("conv2d: <conv(x), g> = <x, conv_backward_data(g)> with no bias, and db sums dout") {
  for (const Conv2dParams& p : {Conv2dParams{3, 4, 7, 9, 3, 2, 0}, Conv2dParams{2, 3, 2, 3, 3, 1, 0}, Conv2dParams{3, 2, 6, 5, 1, 2, 0}}) {
    CAPTURE(p.stride);
    const std::vector<float> x = random(p.in_size(), 3), g = random(p.out_size(), 4);
    std::vector<float> w = random(p.weights(), 5), y(p.out_size()), dx(p.in_size()), dw(p.weights());
    for (size_t c = 0; c < p.cout; ++c) w[p.weights() - p.cout + c] = 0.f;  // no bias
    cpu_ref::conv2d(p, x.data(), w.data(), y.data());
    cpu_ref::conv2d_backward_data(p, g.data(), w.data(), dx.data());
    cpu_ref::conv2d_backward_weights(p, g.data(), x.data(), dw.data());
    double lhs = 0, rhs = 0, scale = 0;
    for (size_t i = 0; i < y.size(); ++i) lhs += double(y[i]) * g[i], scale += std::fabs(double(y[i]) * g[i]);
    for (size_t i = 0; i < x.size(); ++i) rhs += double(x[i]) * dx[i];
    CHECK(std::fabs(lhs - rhs) <= 1e-5 * scale);
    const size_t plane = size_t(p.oh()) * p.ow();
    for (size_t c = 0; c < p.cout; ++c) {
      double s = 0;
      for (size_t i = 0; i < plane; ++i) s += g[c * plane + i];
      CHECK(std::fabs(dw[p.weights() - p.cout + c] - s) <= 1e-5 * double(plane));
    }
  }
}

TEST_CASE("conv2d: shapes it cannot run are refused before any work, on every backend") {
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    auto a = be->alloc(64), b = be->alloc(64), c = be->alloc(64);
    for (const Conv2dParams& p : {Conv2dParams{1, 1, 4, 4, 5, 1, 0}, Conv2dParams{1, 1, 4, 4, 3, 3, 0}, Conv2dParams{1, 1, 1, 4, 3, 1, 0},
                                  Conv2dParams{0, 1, 4, 4, 3, 1, 0}})
      CHECK_THROWS_AS(be->conv2d(p, *a, *b, *c), Error);
    CHECK_THROWS_WITH_AS(be->conv2d({2, 2, 8, 8, 3, 1, 0}, *a, *b, *c), doctest::Contains("conv2d in view holds 64 floats, op needs 128"), Error);
  }
}

TEST_CASE("upsample2x: PyTorch's bilinear x2 (align_corners = False), and its adjoint") {
  for (const UpsampleParams& p : {UpsampleParams{2, 5, 7}, UpsampleParams{1, 1, 4}, UpsampleParams{1, 6, 1}, UpsampleParams{3, 2, 2}}) {
    CAPTURE(p.h);
    CAPTURE(p.w);
    const std::vector<float> in = random(p.in_size(), 6), g = random(p.out_size(), 7);
    std::vector<float> out(p.out_size()), din(p.in_size());
    cpu_ref::upsample2x(p, in.data(), out.data());
    cpu_ref::upsample2x_backward(p, g.data(), din.data());
    // src = (dst + 1/2) / 2 - 1/2, clamped below at 0; the upper neighbour clamped to n - 1.
    auto axis = [](int dst, int n, int& i0, int& i1, double& l1) {
      const double src = std::max(0.0, (dst + 0.5) / 2 - 0.5);
      i0 = int(src), i1 = std::min(i0 + 1, n - 1), l1 = src - i0;
    };
    double err = 0, lhs = 0, rhs = 0, scale = 0;
    const int H = int(p.h), W = int(p.w);
    for (uint32_t c = 0; c < p.planes; ++c)
      for (int Y = 0; Y < 2 * H; ++Y)
        for (int X = 0; X < 2 * W; ++X) {
          int y0, y1, x0, x1;
          double ly, lx;
          axis(Y, H, y0, y1, ly);
          axis(X, W, x0, x1, lx);
          auto at = [&](int y, int x) { return double(in[(size_t(c) * H + y) * W + x]); };
          const double ref = (1 - ly) * ((1 - lx) * at(y0, x0) + lx * at(y0, x1)) + ly * ((1 - lx) * at(y1, x0) + lx * at(y1, x1));
          const size_t k = (size_t(c) * 2 * H + Y) * 2 * W + X;
          err = std::max(err, std::fabs(out[k] - ref));
          lhs += double(out[k]) * g[k], scale += std::fabs(double(out[k]) * g[k]);
        }
    CHECK(err <= 1e-6);
    for (size_t i = 0; i < in.size(); ++i) rhs += double(in[i]) * din[i];
    CHECK(std::fabs(lhs - rhs) <= 1e-5 * scale);
  }
}

TEST_CASE("batch_norm: per-image statistics in double (PyTorch's training-mode BatchNorm2d, biased variance) and its gradient") {
  for (const BatchNormParams& p : {BatchNormParams{3, 50, 1e-5f}, BatchNormParams{2, 70001, 1e-5f}, BatchNormParams{1, 1, 1e-5f}}) {
    CAPTURE(p.n);
    const size_t C = p.channels, n = p.n;
    std::vector<float> x = random(p.size(), 8), a = random(2 * C, 9), g = random(p.size(), 10);
    for (size_t i = 0; i < x.size(); ++i) x[i] = 3.f + 2.f * x[i];  // a mean far from zero
    std::vector<float> y(p.size()), st(3 * C), grad(2 * C), dx = g;
    cpu_ref::batch_norm(p, x.data(), a.data(), y.data(), st.data());
    cpu_ref::batch_norm_backward(p, x.data(), st.data(), grad.data(), dx.data());
    double ey = 0, edx = 0, eg = 0;
    for (size_t c = 0; c < C; ++c) {
      double m = 0, v = 0;
      for (size_t i = 0; i < n; ++i) m += x[c * n + i];
      m /= double(n);
      for (size_t i = 0; i < n; ++i) v += (x[c * n + i] - m) * (x[c * n + i] - m);
      v /= double(n);
      const double inv = 1 / std::sqrt(v + 1e-5);
      double sd = 0, sx = 0;
      for (size_t i = 0; i < n; ++i) {
        const double xh = (x[c * n + i] - m) * inv;
        ey = std::max(ey, std::fabs(y[c * n + i] - (a[c] * xh + a[C + c])));
        sd += g[c * n + i], sx += g[c * n + i] * xh;
      }
      eg = std::max({eg, std::fabs(grad[c] - sx) / std::max(1.0, std::fabs(sx)), std::fabs(grad[C + c] - sd) / std::max(1.0, std::fabs(sd))});
      for (size_t i = 0; i < n; ++i) {  // dx = gamma inv (dy - mean(dy) - xh mean(dy xh))
        const double xh = (x[c * n + i] - m) * inv;
        edx = std::max(edx, std::fabs(dx[c * n + i] - a[c] * inv * (g[c * n + i] - sd / n - xh * sx / n)));
      }
    }
    CHECK(ey <= 1e-4);
    CHECK(edx <= 1e-4);
    CHECK(eg <= 1e-4);
  }
}

TEST_CASE("conv2d_backward_weights: a plane of several chunks gives the one-pass sum's value") {
  const Conv2dParams p{2, 3, 150, 64, 3, 1, 0};  // 64 rows a chunk: 3 chunks
  REQUIRE(p.grad_chunks() == 3);
  const std::vector<float> x = random(p.in_size(), 11), d = random(p.out_size(), 12);
  std::vector<float> dw(p.weights());
  cpu_ref::conv2d_backward_weights(p, d.data(), x.data(), dw.data());
  const size_t taps = size_t(p.cin) * 9;
  double err = 0;
  auto mirror = [](int i, int n) { return i < 0 ? -i : i >= n ? 2 * n - 2 - i : i; };
  for (uint32_t co = 0; co < p.cout; ++co) {
    double db = 0;
    for (size_t i = 0; i < size_t(p.h) * p.w; ++i) db += d[co * p.h * p.w + i];
    err = std::max(err, std::fabs(dw[p.cout * taps + co] - db));
    for (uint32_t ci = 0; ci < p.cin; ++ci)
      for (int ky = 0; ky < 3; ++ky)
        for (int kx = 0; kx < 3; ++kx) {
          double s = 0;
          for (int oy = 0; oy < int(p.h); ++oy)
            for (int ox = 0; ox < int(p.w); ++ox)
              s += double(d[(co * p.h + oy) * p.w + ox]) * x[(ci * p.h + mirror(oy + ky - 1, p.h)) * p.w + mirror(ox + kx - 1, p.w)];
          err = std::max(err, std::fabs(dw[co * taps + (ci * 3 + ky) * 3 + kx] - s));
        }
  }
  CHECK(err <= 1e-3);  // sums of 9600 terms of magnitude < 1 in float
}
