#pragma once
// The loss history of a run (loss.csv, loss.png, the Python result's `loss`): points at the
// steps where the drive loop measured the loss (about 20 per batch or window, and the last;
// the INR: every checked step, at least every 10th, its rendered residual at about 20 of them).
#include <cmath>
#include <limits>
#include <vector>

#include "core/metrics.hpp"
#include "core/video.hpp"

namespace stinr::pipeline {

struct LossPoint {
  int batch = 0;          // the batch (frame-by-frame methods) or window (INR) it belongs to
  int iteration = 0;      // within its batch
  double seconds = 0;     // since the run started
  double data_residual = 0;  // 1/2 ||A x - y||^2 of the batch, in the method's units
  double objective = 0;      // what the method minimises: the residual plus its regulariser (the INR: its loss)
  double psnr = std::numeric_limits<double>::quiet_NaN();  // against the truth, when given (else NaN)
  double ssim = std::numeric_limits<double>::quiet_NaN();
  double held_out = std::numeric_limits<double>::quiet_NaN();  // the INR's held-out loss, where validated (else NaN)
};

// Isotropic TV with forward differences, zero past the last row and column (recon/tv_prox.hpp).
double tv_isotropic(const Video& x);
// Space-time TV (recon/tv_prox.hpp): the frames of x as one video, the temporal difference
// weighted by mu_t; joint: one norm over (dy, dx, mu_t dt), else |(dy, dx)| + mu_t |dt|.
double tv_space_time(const Video& x, double mu_t, bool joint);
// Anisotropic TV with circular forward differences (ADMM's Psi, recon/admm.hpp).
double tv_anisotropic_circular(const Video& x);

// The quality of frames x against truth frames of the same shape as reconstructions are scored
// everywhere (reconstruct's result, the history, bench tradeoff): negative values clipped at 0,
// then core/metrics' evaluate with the least-squares scale fitted.
VideoMetrics quality(const Video& truth, Video x);
// Its PSNR and SSIM into p.
void score(LossPoint& p, const Video& truth, const Video& x);

}  // namespace stinr::pipeline
