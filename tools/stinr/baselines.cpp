#include "baselines.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "progress.hpp"
#include "recon/admm.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/fista.hpp"
#include "recon/wiener.hpp"

namespace stinr::cli {
namespace {

// One factor for all channels, so the colour balance of a sum-1-per-channel PSF is kept:
// the mean over channels of ||h_c||^2 becomes 1.
Video unit_energy(const Video& psf) {
  double e = 0;
  for (float v : psf.data) e += double(v) * v;
  Video p = psf;
  const double s = 1 / std::sqrt(e / psf.shape.channels);
  for (auto& v : p.data) v = float(v * s);
  return p;
}

// Runs an iterative algorithm object to its end with progress and a loss every few steps.
template <class Alg>
void drive(Alg& alg, const std::string& label, int iters, bool show) {
  std::unique_ptr<Progress> progress;
  if (show) progress = std::make_unique<Progress>(label, iters, std::max(1, iters / 10));
  const int loss_every = std::max(1, iters / 20);
  while (!alg.done()) {
    alg.step();
    const int it = alg.iteration();
    if (progress) progress->update(it, it % loss_every == 0 || alg.done() ? alg.data_residual() : -1);
  }
  if (progress) progress->finish();
}

}  // namespace

double zero_residual(const Video& meas) {
  double z = 0;
  for (float v : meas.data) z += 0.5 * double(v) * v;
  return z;
}

bool is_baseline(const std::string& m) { return m == "fista" || m == "fista-avg" || m == "admm" || m == "wiener"; }

BaselineResult run_baseline(Backend& be, const Video& psf, const Video& meas, const BaselineSpec& spec) {
  if (!is_baseline(spec.method)) bad_input("unknown baseline method '" + spec.method + "'");
  const Shape& s = meas.shape;
  const int F = s.frames;
  const bool avg = spec.method == "fista-avg";
  const int window = spec.window > 0 ? std::min(spec.window, F) : F;
  BaselineResult res;
  res.rec = Video(s);
  res.iterations = spec.method == "wiener" ? 1 : spec.iters;
  res.tv = spec.tv >= 0 ? spec.tv : (spec.method == "admm" ? kDefaultTvAdmm : kDefaultTvFista);
  res.lambda = spec.lambda >= 0 ? spec.lambda : kDefaultWienerLambda;
  const Video psf_unit = unit_energy(psf);
  const auto t0 = std::chrono::steady_clock::now();
  for (int f0 = 0; f0 < F; f0 += window, ++res.batches) {
    const int n = std::min(window, F - f0);
    Video y = meas.frames(f0, n);
    if (avg) {  // the mean of the window's measurements, reconstructed once
      Video mean(Shape{1, s.channels, s.height, s.width});
      for (int f = 0; f < n; ++f)
        for (size_t i = 0; i < mean.data.size(); ++i) mean.data[i] += y.plane(f, 0)[i] / float(n);
      y = std::move(mean);
    }
    if (spec.method == "admm") {  // the tutorial's units: each frame of unit L2 norm on average
      double e = 0;
      for (float v : y.data) e += double(v) * v;
      if (e > 0)
        for (auto& v : y.data) v = float(v / std::sqrt(e / n));
    }
    res.zero_residual += zero_residual(y);
    auto yb = be.alloc(y.data.size());
    be.upload(*yb, y.data.data());
    std::vector<float> x(y.data.size());
    const std::string label = spec.method + " frames " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1);
    if (spec.method == "fista" || avg) {
      DiffuserModel A(be, psf, y.shape.frames);
      FistaConfig cfg;
      cfg.weight = res.tv;
      cfg.iterations = spec.iters;
      Fista alg(A, *yb, cfg);
      drive(alg, label, spec.iters, spec.progress);
      res.residual += alg.data_residual();
      be.download(alg.x(), x.data());
    } else if (spec.method == "admm") {
      AdmmConfig cfg;
      cfg.mu1 = spec.mu1, cfg.mu2 = spec.mu2, cfg.mu3 = spec.mu3, cfg.tau = res.tv;
      cfg.iterations = spec.iters;
      Admm alg(be, psf_unit, *yb, n, cfg);
      drive(alg, label, spec.iters, spec.progress);
      res.residual += alg.data_residual();
      be.download(alg.estimate(), x.data());
    } else {
      Wiener wf(be, psf_unit, n, res.lambda);
      auto xb = be.alloc(y.data.size());
      wf.solve(*yb, *xb);
      be.download(*xb, x.data());
      // The data term of the forward model for the cropped estimate.
      DiffuserModel A(be, psf_unit, n);
      auto axb = be.alloc(y.data.size());
      A.apply(*xb, *axb);
      std::vector<float> ax(x.size());
      be.download(*axb, ax.data());
      for (size_t i = 0; i < ax.size(); ++i) res.residual += 0.5 * double(ax[i] - y.data[i]) * (ax[i] - y.data[i]);
    }
    for (int f = 0; f < n; ++f) {
      const float* src = x.data() + (avg ? 0 : size_t(f) * s.channels * s.plane());
      std::copy(src, src + size_t(s.channels) * s.plane(), res.rec.plane(f0 + f, 0));
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace stinr::cli
