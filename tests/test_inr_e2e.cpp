// The INR against the frame-by-frame baselines on a small seeded simulated hydra at high noise
// (10 max photons), on the CPU backend (the kernels' Vulkan parity is checked elsewhere), all
// through the library API the command line and the Python module use (pipeline::reconstruct):
// FISTA-TV at its best of three TV weights, averaged FISTA-TV, and the INR's small preset.
// Margins are the measured ones less room for another compiler and for the INR's sensitivity to its start (docs/quality.md).
#include <algorithm>

#include "helpers.hpp"
#include "pipeline/reconstruct.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

using namespace stinr;

TEST_CASE("INR: level with FISTA-TV at its best weight in PSNR and ahead in SSIM, ahead of averaged FISTA in both, on hydra at 10 photons") {
  Backend& be = test::cpu();
  const int N = 64, F = 10;
  SensorModel sensor;
  sensor.photons = 10;
  const Simulation sim = simulate(be, render_scene("hydra", F, 1, N, N, 1), microlens_psf(N, N, 1, 1, MicrolensMask{}),
                                  sensor, 2);
  pipeline::Options o;
  o.truth = sim.truth;
  o.history = false;
  auto run = [&] { return *pipeline::reconstruct(be, sim.psf, sim.sensor.counts, o).quality; };

  VideoMetrics best_fista;
  best_fista.psnr_mean = best_fista.ssim_mean = -1;
  o.method = "fista";
  o.fista.iters = 200;
  for (float tv : {1e-3f, 3e-3f, 1e-2f}) {
    o.fista.tv = tv;
    const VideoMetrics m = run();
    best_fista.psnr_mean = std::max(best_fista.psnr_mean, m.psnr_mean);  // best of each, even from different weights
    best_fista.ssim_mean = std::max(best_fista.ssim_mean, m.ssim_mean);
  }
  o.method = "fista-avg";
  o.fista.tv = 3e-3f;
  const VideoMetrics avg = run();

  o.method = "inr";
  o.inr.preset = "small";  // 4 cycles, (x, y) encoded for the Motion MLP with 2 levels, lr 3e-3 object /
  o.inr.iters = 1500;      // 1e-2 motion (docs/inr.md); no warm start or validation (a named preset)
  const VideoMetrics m = run();
  MESSAGE("10 photons, PSNR / SSIM: FISTA-TV best " << best_fista.psnr_mean << " / " << best_fista.ssim_mean
          << ", averaged " << avg.psnr_mean << " / " << avg.ssim_mean << ", INR " << m.psnr_mean << " / " << m.ssim_mean);
  // Measured: INR 20.37 / 0.832, FISTA-TV's best 20.38 / 0.723, averaged 19.55 / 0.770 (20.55 /
  // 0.837 when the ceiling came from the mean of the frames, which clips a moving bright object:
  // tests/test_inr_range.cpp). The run is deterministic (same seed, same bits), but the INR's
  // result moves by up to +-1 dB with small changes to its start (docs/quality.md): the margins
  // are what it must keep, not what it measured.
  CHECK(m.psnr_mean > best_fista.psnr_mean - 0.3);
  CHECK(m.ssim_mean > best_fista.ssim_mean + 0.08);
  CHECK(m.psnr_mean > avg.psnr_mean + 0.5);
  CHECK(m.ssim_mean > avg.ssim_mean + 0.05);
}
