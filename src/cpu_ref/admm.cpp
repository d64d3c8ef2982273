// Mirrors shaders/admm_tv.comp, admm_v.comp, admm_r.comp and admm_xspec.comp: the same
// operations per pixel, in the same order (AdmmTvParams ... in ops/op_params.hpp).
#include <cmath>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

namespace {
inline float soft(float t, float c) {
  const float a = std::fabs(t) - c;
  const float m = a > 0.f ? a : 0.f;
  return t < 0.f ? -m : m;
}
}  // namespace

void admm_tv(const AdmmTvParams& p, const float* x, float* u, float* eta) {
  const size_t n = size_t(p.ny) * p.nx;
  parallel_for(size_t(p.planes) * p.ny, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.ny, i = r % p.ny, down = (i + 1) % p.ny;
      const float* X = x + plane * p.ny * p.stride;
      float* U = u + 2 * plane * n;
      float* E = eta + 2 * plane * n;
      for (size_t j = 0; j < p.nx; ++j) {
        const size_t k = i * p.nx + j, right = j + 1 < p.nx ? j + 1 : 0;
        const float xc = X[i * p.stride + j];
        const float d0 = X[down * p.stride + j] - xc;
        const float d1 = X[i * p.stride + right] - xc;
        const float e0 = E[k] + p.mu2 * (d0 - U[k]);
        const float e1 = E[n + k] + p.mu2 * (d1 - U[n + k]);
        U[k] = soft(d0 + e0 * p.inv_mu2, p.thresh);
        U[n + k] = soft(d1 + e1 * p.inv_mu2, p.thresh);
        E[k] = e0;
        E[n + k] = e1;
      }
    }
  }, 8);
}

void admm_v(const AdmmVParams& p, float* mx, const float* y, float* xi, float* v) {
  const size_t n = size_t(p.ny) * p.nx;
  parallel_for(size_t(p.planes) * p.ny, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.ny, i = r % p.ny;
      float* B = mx + (plane * p.ny + i) * p.stride;
      const float* Y = y + (plane * p.h + i) * p.w;
      float* XI = xi + plane * n + i * p.nx;
      float* V = v + plane * n + i * p.nx;
      for (size_t j = 0; j < p.nx; ++j) {
        const float m = B[j];
        const float e = XI[j] + p.mu1 * (m - V[j]);
        const bool inside = i < p.h && j < p.w;
        const float cty = inside ? Y[j] : 0.f;
        const float vn = ((e + p.mu1 * m) + cty) * (inside ? p.div_in : p.div_out);
        B[j] = p.mu1 * vn - e;
        XI[j] = e;
        V[j] = vn;
      }
      for (size_t j = p.nx; j < p.stride; ++j) B[j] = 0.f;
    }
  }, 8);
}

void admm_r(const AdmmRParams& p, float* x, const float* u, const float* eta, float* wr) {
  const size_t n = size_t(p.ny) * p.nx;
  parallel_for(size_t(p.planes) * p.ny, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.ny, i = r % p.ny, up = i > 0 ? i - 1 : p.ny - 1;
      float* A = x + (plane * p.ny + i) * p.stride;
      const float* U = u + 2 * plane * n;
      const float* E = eta + 2 * plane * n;
      float* W = wr + 2 * plane * n;
      for (size_t j = 0; j < p.nx; ++j) {
        const size_t k = i * p.nx + j, left = j > 0 ? j - 1 : p.nx - 1;
        const float x0 = A[j];
        const float rho = W[n + k] + p.mu3 * (x0 - W[k]);
        float w;
        if (p.nonneg != 0) {
          const float t = rho * p.inv_mu3 + x0;
          w = t > 0.f ? t : 0.f;
        } else {
          w = (p.mu3 * x0 + rho) * p.wdiv;
        }
        const size_t ku = up * p.nx + j, kl = i * p.nx + left;
        const float a_here = p.mu2 * U[k] - E[k], a_up = p.mu2 * U[ku] - E[ku];
        const float b_here = p.mu2 * U[n + k] - E[n + k], b_left = p.mu2 * U[n + kl] - E[n + kl];
        const float psit = (a_up - a_here) + (b_left - b_here);
        A[j] = (p.mu3 * w - rho) + psit;
        W[k] = w;
        W[n + k] = rho;
      }
      for (size_t j = p.nx; j < p.stride; ++j) A[j] = 0.f;
    }
  }, 8);
}

void admm_xspec(const AdmmXspecParams& p, float* a, float* b, const float* h, const float* rdiv) {
  const size_t n = p.plane_complex();
  parallel_for(p.planes, [&](size_t p0, size_t p1) {
    for (size_t plane = p0; plane < p1; ++plane) {
      float* A = a + 2 * plane * n;
      float* B = b + 2 * plane * n;
      const float* H = h + 2 * (plane % p.kernel_planes) * n;
      const float* R = rdiv + (plane % p.kernel_planes) * n;
      for (size_t k = 0; k < n; ++k) {
        const float hr = H[2 * k], hi = H[2 * k + 1], br = B[2 * k], bi = B[2 * k + 1];
        const float ar = (A[2 * k] + (hr * br + hi * bi)) * R[k];
        const float ai = (A[2 * k + 1] + (hr * bi - hi * br)) * R[k];
        A[2 * k] = ar;
        A[2 * k + 1] = ai;
        B[2 * k] = hr * ar - hi * ai;
        B[2 * k + 1] = hr * ai + hi * ar;
      }
    }
  });
}

}  // namespace stinr::cpu_ref
