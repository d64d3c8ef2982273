#include "baselines.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "core/error.hpp"
#include "core/format.hpp"
#include "progress.hpp"
#include "recon/admm.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/weighted_operator.hpp"
#include "recon/drive.hpp"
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

// drive (recon/drive.hpp) with progress and a loss shown every 1/20 of the run.
template <class Alg>
int run(Alg& alg, const std::string& label, int iters, bool show, double start, const DivergenceGuard& guard,
        const std::atomic<bool>* interrupt, std::function<std::string()> settings) {
  std::unique_ptr<Progress> progress;
  if (show) progress = std::make_unique<Progress>(label, iters, std::max(1, iters / 10));
  DriveHooks hooks;
  hooks.loss_every = show ? std::max(1, iters / 20) : 0;
  if (progress) hooks.on_step = [&](int it, double loss) { progress->update(it, loss); };
  hooks.on_rollback = [](const std::string& what) { std::fprintf(stderr, "%s\n", what.c_str()); };
  hooks.settings = std::move(settings);
  if (interrupt) hooks.stop = [interrupt] { return interrupt->load(); };
  const int rollbacks = drive(alg, label, start, guard, hooks);
  if (progress) progress->finish();
  return rollbacks;
}

}  // namespace

double zero_residual(const Video& meas) {
  double z = 0;
  for (float v : meas.data) z += 0.5 * double(v) * v;
  return z;
}

bool is_baseline(const std::string& m) { return m == "fista" || m == "fista-avg" || m == "admm" || m == "wiener"; }

BaselineResult run_baseline(Backend& be, const Video& psf, const Video& meas, const BaselineSpec& spec,
                            const DivergenceGuard& guard) {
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
    Video w = spec.weights.data.empty() ? Video() : spec.weights.frames(f0, n);
    if (avg) {  // the mean of the window's measurements, reconstructed once
      Video mean(Shape{1, s.channels, s.height, s.width});
      for (int f = 0; f < n; ++f)
        for (size_t i = 0; i < mean.data.size(); ++i) mean.data[i] += y.plane(f, 0)[i] / float(n);
      y = std::move(mean);
      if (!w.data.empty()) {
        Video all(Shape{1, s.channels, s.height, s.width}, 1.f);
        for (int f = 0; f < n; ++f)
          for (size_t i = 0; i < all.data.size(); ++i) all.data[i] *= w.plane(f, 0)[i];
        w = std::move(all);
      }
    }
    if (!w.data.empty() && (spec.method == "fista" || avg))
      for (size_t i = 0; i < y.data.size(); ++i) y.data[i] *= w.data[i];  // W y: the kept values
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
    int stopped_at = -1;  // the iteration an interrupt stopped this batch at
    const std::string label = spec.method + " frames " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1);
    if (spec.method == "fista" || avg) {
      DiffuserModel model(be, psf, y.shape.frames);
      std::unique_ptr<WeightedOperator> weighted;
      if (!w.data.empty()) weighted = std::make_unique<WeightedOperator>(model, w.data);
      LinearOperator& A = weighted ? static_cast<LinearOperator&>(*weighted) : model;
      FistaConfig cfg;
      cfg.weight = res.tv;
      cfg.iterations = spec.iters;
      cfg.step_scale = spec.fista_step_scale;
      Fista alg(A, *yb, cfg);
      res.rollbacks += run(alg, label, spec.iters, spec.progress, zero_residual(y), guard, spec.interrupt, [&] {
        return "step " + num(alg.step_scale()) + "/L with L = " + num(alg.lipschitz()) + " from power iteration; --tv " +
               num(res.tv) + "; the PSF or the measurements may hold extreme values";
      });
      res.residual += alg.data_residual();
      be.download(alg.x(), x.data());
      stopped_at = alg.done() ? -1 : alg.iteration();
    } else if (spec.method == "admm") {
      AdmmConfig cfg;
      cfg.mu1 = spec.mu1, cfg.mu2 = spec.mu2, cfg.mu3 = spec.mu3, cfg.tau = res.tv;
      cfg.iterations = spec.iters;
      Admm alg(be, psf_unit, *yb, n, cfg);
      res.rollbacks += run(alg, label, spec.iters, spec.progress, zero_residual(y), guard, spec.interrupt, [&] {
        return "--mu1 " + num(cfg.mu1) + " --mu2 " + num(cfg.mu2) + " --mu3 " + num(cfg.mu3) + " --tv " + num(res.tv) +
               "; ADMM has no step size to halve: try the default penalties, or --method fista";
      });
      res.residual += alg.data_residual();
      be.download(alg.estimate(), x.data());
      stopped_at = alg.done() ? -1 : alg.iteration();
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
    if (spec.interrupt && spec.interrupt->load()) {
      res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const bool whole = stopped_at < 0;  // this batch finished before the signal was seen
      throw BaselineInterrupted{std::move(res), whole ? f0 + n : f0, whole ? spec.iters : stopped_at};
    }
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace stinr::cli
