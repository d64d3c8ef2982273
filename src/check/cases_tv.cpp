// Kernel-check cases: The TV solvers' ops: FGP's halves, ADMM's updates, the TV and motion-TV priors' gradients.
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "check/kernel_cases.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cases {

void add_tv_cases(std::vector<KernelCase>& cases) {
  // FGP halves at a 1x1 plane, awkward sizes and 3 planes; lambda and step of both signs of
  // magnitude, with and without non-negativity. Dual inputs of magnitude up to 2 exercise the
  // projection.
  for (auto [planes, h, w] : {std::array<uint32_t, 3>{1, 1, 1}, {1, 7, 5}, {3, 33, 47}, {2, 128, 96}}) {
    const size_t n = size_t(planes) * h * w;
    auto big = [](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      for (auto& v : d) v = rng.uniform(-2.f, 2.f);
    };
    for (uint32_t nonneg : {0u, 1u}) {
      const FgpPrimalParams p{planes, h, w, nonneg, 0.37f};
      cases.push_back({"fgp_primal", dims({planes, h, w}) + (nonneg ? " nonneg" : ""), Parity::Exact, 0, "",
                       {{n, Role::In, {}}, {2 * n, Role::In, big}, {n, Role::Out, {}}},
                       [p](Backend& be, const std::vector<View>& v) { be.fgp_primal(p, v[0], v[1], v[2]); }});
    }
    const FgpDualParams d{planes, h, w, 1.f / (8 * 0.37f)};
    cases.push_back({"fgp_dual", dims({planes, h, w}), Parity::Exact, 0, "",
                     {{2 * n, Role::In, big}, {n, Role::In, {}}, {2 * n, Role::Out, {}}},
                     [d](Backend& be, const std::vector<View>& v) { be.fgp_dual(d, v[0], v[1], v[2]); }});
    cases.back().device_bound = kDeviceBound;
    cases.push_back({"fgp_dual", dims({planes, h, w}) + " in place", Parity::Exact, 0, "",
                     {{2 * n, Role::InOut, big}, {n, Role::In, {}}},
                     [d](Backend& be, const std::vector<View>& v) { be.fgp_dual(d, v[0], v[1], v[0]); }});
    cases.back().device_bound = kDeviceBound;
  }

  // The space-time FGP halves: one frame (no temporal term), several frames of one and of three
  // channels, a window at the time target's size; every projection, mu_t of 0.5 and 2 (the
  // temporal steps a different magnitude from the spatial ones), with and without
  // non-negativity; the dual in place.
  for (auto [frames, channels, h, w] : {std::array<uint32_t, 4>{1, 1, 1, 1}, {3, 1, 7, 5}, {4, 3, 11, 13}, {12, 1, 72, 96}}) {
    const size_t n = size_t(frames) * channels * h * w;
    auto big = [](std::vector<float>& d, uint64_t seed) {
      Rng rng(seed);
      for (auto& v : d) v = rng.uniform(-2.f, 2.f);
    };
    const std::string size = dims({frames, channels, h, w});
    for (float mu : {0.5f, 2.f}) {
      const std::string m = " mu_t " + num(mu);
      for (uint32_t nonneg : {0u, 1u}) {
        const FgpStPrimalParams p{frames, channels, h, w, nonneg, 0.37f, mu};
        cases.push_back({"fgp_st_primal", size + m + (nonneg ? " nonneg" : ""), Parity::Exact, 0, "",
                         {{n, Role::In, {}}, {3 * n, Role::In, big}, {n, Role::Out, {}}},
                         [p](Backend& be, const std::vector<View>& v) { be.fgp_st_primal(p, v[0], v[1], v[2]); }});
      }
      for (uint32_t proj : {kFgpNoProjection, kFgpIsotropic, kFgpAnisotropicTime}) {
        const float step = 1.f / ((8 + 4 * mu * mu) * 0.37f);
        const FgpStDualParams d{frames, channels, h, w, proj, step, proj == kFgpIsotropic ? step : 3 * step, mu};
        const std::string v = size + m + (proj == kFgpNoProjection ? " linear" : proj == kFgpIsotropic ? " isotropic" : " anisotropic");
        cases.push_back({"fgp_st_dual", v, Parity::Exact, 0, "",
                         {{3 * n, Role::In, big}, {n, Role::In, {}}, {3 * n, Role::Out, {}}},
                         [d](Backend& be, const std::vector<View>& b) { be.fgp_st_dual(d, b[0], b[1], b[2]); }});
        cases.back().device_bound = kDeviceBound;
        if (proj != kFgpIsotropic) continue;
        cases.push_back({"fgp_st_dual", v + " in place", Parity::Exact, 0, "",
                         {{3 * n, Role::InOut, big}, {n, Role::In, {}}},
                         [d](Backend& be, const std::vector<View>& b) { be.fgp_st_dual(d, b[0], b[1], b[0]); }});
        cases.back().device_bound = kDeviceBound;
      }
    }
  }

  // ADMM kernels on padded grids: a 2x2 grid (every neighbour wraps), awkward sizes with a
  // sensor window, and 3 planes at a realistic size; both w-updates; the tutorial's mu
  // magnitudes and O(1) ones (the latter make every term matter in the rounding).
  for (auto [planes, ny, nx, h, w] : {std::array<uint32_t, 5>{1, 2, 2, 1, 1}, {2, 12, 10, 6, 5},
                                      {1, 30, 36, 15, 18}, {3, 150, 200, 75, 100}}) {
    const uint32_t stride = 2 * (nx / 2 + 1);
    const size_t n = size_t(planes) * ny * nx, ns = size_t(planes) * ny * stride;
    const std::string v = dims({planes, ny, nx});
    for (auto [mu1, mu2, mu3, tau] : {std::array<float, 4>{1e-6f, 1e-5f, 4e-5f, 1e-4f}, {0.37f, 0.61f, 1.3f, 0.2f}}) {
      const std::string m = " mu " + num(mu2);
      const AdmmTvParams t{planes, ny, nx, stride, mu2, 1.f / mu2, tau / mu2};
      cases.push_back({"admm_tv", v + m, Parity::Exact, 0, "",
                       {{ns, Role::In, {}}, {2 * n, Role::InOut, {}}, {2 * n, Role::InOut, {}}},
                       [t](Backend& be, const std::vector<View>& b) { be.admm_tv(t, b[0], b[1], b[2]); }});
      const AdmmVParams a{planes, ny, nx, stride, h, w, mu1, 1.f / (1.f + mu1), 1.f / mu1};
      cases.push_back({"admm_v", v + " sensor " + dims({h, w}) + m, Parity::Exact, 0, "",
                       {{ns, Role::InOut, {}}, {size_t(planes) * h * w, Role::In, {}}, {n, Role::InOut, {}},
                        {n, Role::InOut, {}}},
                       [a](Backend& be, const std::vector<View>& b) { be.admm_v(a, b[0], b[1], b[2], b[3]); }});
      for (uint32_t nonneg : {0u, 1u}) {
        const AdmmRParams r{planes, ny, nx, stride, nonneg, mu2, mu3, 1.f / mu3, 1.f / (mu3 + 0.5f)};
        cases.push_back({"admm_r", v + (nonneg ? " nonneg" : " quadratic") + m, Parity::Exact, 0, "",
                         {{ns, Role::InOut, {}}, {2 * n, Role::In, {}}, {2 * n, Role::In, {}}, {2 * n, Role::InOut, {}}},
                         [r](Backend& be, const std::vector<View>& b) { be.admm_r(r, b[0], b[1], b[2], b[3]); }});
      }
    }
    std::vector<uint32_t> kernel_planes{1u};
    if (planes > 1) kernel_planes.push_back(planes);  // one PSF for all planes, or one per plane
    for (uint32_t kplanes : kernel_planes) {
      const AdmmXspecParams x{planes, kplanes, nx / 2 + 1, ny};
      const size_t c = x.plane_complex();
      cases.push_back({"admm_xspec", dims({planes, ny, nx / 2 + 1}) + " by " + std::to_string(kplanes) + " kernel plane(s)",
                       Parity::Exact, 0, "",
                       {{2 * planes * c, Role::InOut, {}}, {2 * planes * c, Role::InOut, {}},
                        {2 * kplanes * c, Role::In, {}}, {kplanes * c, Role::In, {}}},
                       [x](Backend& be, const std::vector<View>& b) { be.admm_xspec(x, b[0], b[1], b[2], b[3]); }});
    }
  }

  // The TV prior's gradient: one pixel (both differences 0), one row, one column, odd planes,
  // two frames of 72 x 96; eps2 small (near the kinks) and large. Accumulated into g.
  for (auto [w, h, planes] : {std::array<uint32_t, 3>{1, 1, 1}, {17, 1, 2}, {1, 13, 1}, {37, 23, 3}, {96, 72, 2}})
    for (float eps2 : {1e-8f, 1e-2f}) {
      const TvGradParams p{w, h, planes, 0.37f, eps2};
      const size_t e = size_t(w) * h * planes;
      cases.push_back({"tv_grad", std::to_string(planes) + " planes of " + std::to_string(h) + "x" + std::to_string(w) + ", eps2 " + num(eps2),
                       Parity::Exact, 0, "", {{e, Role::In, {}}, {e, Role::InOut, {}}},
                       [p](Backend& be, const std::vector<View>& b) { be.tv_grad(p, b[0], b[1]); }});
      cases.back().device_bound = kDeviceBound;
    }
  // The motion-TV prior's gradient: one frame (no pairs), two and three frames, a frame pair of
  // 72 x 96 points; eps2 small (near the kink) and large. Accumulated into g.
  for (auto [points, frames] : {std::array<uint32_t, 2>{5, 1}, {1, 2}, {257, 3}, {6912, 2}})
    for (float eps2 : {1e-8f, 1e-2f}) {
      const MotionTvGradParams p{points, frames, 0.37f, eps2};
      const size_t e = size_t(points) * frames * 2;
      cases.push_back({"motion_tv_grad", std::to_string(frames) + " frames of " + std::to_string(points) + " points, eps2 " + num(eps2),
                       Parity::Exact, 0, "", {{e, Role::In, {}}, {e, Role::InOut, {}}},
                       [p](Backend& be, const std::vector<View>& b) { be.motion_tv_grad(p, b[0], b[1]); }});
      cases.back().device_bound = kDeviceBound;
    }
}

}  // namespace stinr::cases
