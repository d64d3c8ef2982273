#pragma once
// The parameters of the ADMM kernels (included by ops/op_params.hpp, where the op list names
// their ops). The push-constant layouts are mirrored in shaders/common/*.glsl: the
// static_asserts pin the sizes.
#include <cstddef>
#include <cstdint>

namespace stinr {

// The ADMM of Antipa et al. 2018 (recon/admm.hpp) on a padded grid of ny x nx per plane: x, the
// convolved image Mx and the FFT work planes in the packed FFT layout (rows of `stride`
// floats, stride >= nx; the kernels that write them write 0 to the columns past nx), every
// other variable dense (ny x nx; two of them, a row plane then a column plane, for Psi).
// Psi x = (x[i+1][j] - x[i][j], x[i][j+1] - x[i][j]) with circular indices, and
//   Psi^T (a, b)[i][j] = (a[i-1][j] - a[i][j]) + (b[i][j-1] - b[i][j]).
// admm_tv: with d = Psi x, eta += mu2 (d - u); then u = soft(d + eta * inv_mu2, thresh),
// soft(t, c) = sign(t) max(|t| - c, 0) (the tutorial's anisotropic TV, thresh = tau / mu2).
struct AdmmTvParams {
  uint32_t planes, ny, nx, stride;
  float mu2, inv_mu2, thresh;
};
// admm_v: xi += mu1 (Mx - v); v = (xi + mu1 Mx + C^T y) * (inside ? div_in : div_out); then
// q = mu1 v - xi overwrites Mx. C is the crop to the sensor window, the top-left h x w; y is
// dense h x w per plane. div_in = 1 / (1 + mu1), div_out = 1 / mu1.
struct AdmmVParams {
  uint32_t planes, ny, nx, stride, h, w;
  float mu1, div_in, div_out;
};
// admm_r: rho += mu3 (x - w); w = max(rho * inv_mu3 + x, 0) when nonneg != 0, else
// (mu3 x + rho) * wdiv (the prox of a quadratic wt/2 ||w||^2, wdiv = 1 / (mu3 + wt)); then
// r = (mu3 w - rho) + Psi^T(mu2 u - eta) overwrites x. w and rho: one buffer, per plane a w
// plane then a rho plane.
struct AdmmRParams {
  uint32_t planes, ny, nx, stride, nonneg;
  float mu2, mu3, inv_mu3, wdiv;
};
// admm_xspec, on half spectra (rows x row complex per plane, the kernels H and the real R with
// one plane per kernel plane, plane p using p % kernel_planes):
//   A = (A + conj(H) B) R;  B = H A.
// With A = F r and B = F q this is the x-update's spectrum and, in B, that of M x.
struct AdmmXspecParams {
  uint32_t planes, kernel_planes, row, rows;
  uint64_t plane_complex() const { return uint64_t(row) * rows; }
};

static_assert(sizeof(AdmmTvParams) == 28 && sizeof(AdmmVParams) == 36 && sizeof(AdmmRParams) == 36 &&
              sizeof(AdmmXspecParams) == 16, "push-constant layouts are mirrored in shaders/");

}  // namespace stinr
