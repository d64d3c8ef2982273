// The INR against the frame-by-frame baselines on a small seeded simulated hydra at high noise
// (10 max photons), on the CPU backend (the kernels' Vulkan parity is checked elsewhere):
// FISTA-TV at its best of three TV weights, averaged FISTA-TV, and the INR with its defaults.
// Margins are the measured ones less room for another compiler (docs/inr.md).
#include <algorithm>
#include <cstdio>

#include "core/metrics.hpp"
#include "helpers.hpp"
#include "inr/inr.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/fista.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

using namespace stinr;

namespace {

Video fista(Backend& be, const Video& psf, const Video& y, float tv) {
  DiffuserModel A(be, psf, y.shape.frames);
  auto yb = be.alloc(y.data.size());
  be.upload(*yb, y.data.data());
  FistaConfig cfg;
  cfg.weight = tv;
  cfg.iterations = 200;
  Fista f(A, *yb, cfg);
  while (!f.done()) f.step();
  Video x(y.shape);
  be.download(f.x(), x.data.data());
  return x;
}

Video averaged(Backend& be, const Video& psf, const Video& y, float tv) {
  const Shape& s = y.shape;
  Video mean(Shape{1, s.channels, s.height, s.width});
  for (int f = 0; f < s.frames; ++f)
    for (size_t i = 0; i < mean.data.size(); ++i) mean.data[i] += y.plane(f, 0)[i] / float(s.frames);
  const Video x = fista(be, psf, mean, tv);
  Video out(s);
  for (int f = 0; f < s.frames; ++f) std::copy(x.data.begin(), x.data.end(), out.plane(f, 0));
  return out;
}

}  // namespace

TEST_CASE("INR beats FISTA-TV (at its best weight) and averaged FISTA on hydra at 10 photons, in PSNR and SSIM") {
  Backend& be = test::cpu();
  const int N = 64, F = 10;
  SensorModel sensor;
  sensor.photons = 10;
  const Simulation sim = simulate(be, render_scene("hydra", F, 1, N, N, 1), microlens_psf(N, N, 1, 1, MicrolensMask{}),
                                  sensor, 2);
  Video y = sim.sensor.counts;
  float ymax = 0;
  for (float v : y.data) ymax = std::max(ymax, v);
  for (float& v : y.data) v /= ymax;

  VideoMetrics best_fista;
  best_fista.psnr_mean = best_fista.ssim_mean = -1;
  for (float tv : {1e-3f, 3e-3f, 1e-2f}) {
    const VideoMetrics m = evaluate(sim.truth, fista(be, sim.psf, y, tv), true);
    best_fista.psnr_mean = std::max(best_fista.psnr_mean, m.psnr_mean);  // best of each, even from different weights
    best_fista.ssim_mean = std::max(best_fista.ssim_mean, m.ssim_mean);
  }
  const VideoMetrics avg = evaluate(sim.truth, averaged(be, sim.psf, y, 3e-3f), true);

  InrConfig cfg = inr_preset("small");
  cfg.iterations = 1500;  // the preset's defaults otherwise: 4 cycles, (x, y) encoded for the Motion
                          // MLP with 2 levels, lr 3e-3 object / 1e-2 motion (docs/inr.md)
  Video est(Shape{1, 1, N, N});
  {
    const Video a = averaged(be, sim.psf, y, 1e-3f);
    std::copy(a.data.begin(), a.data.begin() + long(est.data.size()), est.data.begin());
  }
  cfg.output_scale = output_scale_from(est);
  Inr inr(be, sim.psf, y, cfg);
  while (!inr.done()) inr.step();
  const VideoMetrics m = evaluate(sim.truth, inr.render(), true);
  MESSAGE("10 photons, PSNR / SSIM: FISTA-TV best " << best_fista.psnr_mean << " / " << best_fista.ssim_mean
          << ", averaged " << avg.psnr_mean << " / " << avg.ssim_mean << ", INR " << m.psnr_mean << " / " << m.ssim_mean);
  // Measured: INR 20.57 / 0.842, FISTA-TV's best 20.38 / 0.723, averaged 19.55 / 0.770. The run
  // is deterministic (same seed, same bits); the room left is for another compiler or libm.
  CHECK(m.psnr_mean > best_fista.psnr_mean + 0.1);
  CHECK(m.ssim_mean > best_fista.ssim_mean + 0.08);
  CHECK(m.psnr_mean > avg.psnr_mean + 0.5);
  CHECK(m.ssim_mean > avg.ssim_mean + 0.05);
}
