#include "pipeline/udn_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/settings.hpp"
#include "pipeline/drive_progress.hpp"
#include "recon/diffuser_model.hpp"

namespace stinr::pipeline {

double UdnFrameFit::data_residual() {
  std::vector<float> h(r.count);
  be.download(r, h.data());
  double s = 0;
  for (float v : h) s += 0.5 * double(v) * v;
  return s;
}

std::string UdnFrameFit::halve(State& s) {
  s.lr *= 0.5f;
  return "the learning rate halved to " + num(s.lr);
}

UdnConfig udn_config(const UdnOptions& o) {
  UdnConfig c = udn_preset(o.preset.value_or("udn-small"));
  if (o.iters) c.iters = *o.iters;
  if (o.lr) c.lr = *o.lr;
  if (o.warm_start) c.warm_start = *o.warm_start;
  if (o.seed) c.seed = *o.seed;
  if (o.noise_stop) c.noise_stop = *o.noise_stop;
  return c;
}

BaselineResult run_udn(Backend& be, const Video& psf, const Video& meas, const UdnSpec& spec, const Observer& obs,
                       const DivergenceGuard& guard) {
  const Shape& s = meas.shape;
  if (!spec.truth.data.empty() && !(spec.truth.shape == s))
    bad_setting("truth", spec.truth.shape.str(), "must have the measurements' shape " + s.str());
  if (!spec.weights.data.empty() && !(spec.weights.shape == s))
    bad_setting("weights", spec.weights.shape.str(), "must have the measurements' shape " + s.str());
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  UdnConfig cfg = spec.cfg;
  {  // The memory budget, before anything is allocated.
    const double need = double(udn_memory_bytes(cfg, s.channels, s.height, s.width)), have = double(be.memory_bytes());
    if (have > 0 && need > have)
      throw Error(ErrorKind::OutOfResources, "udn: the " + cfg.preset + " network needs " + num(need / 1e9) + " GB for frames of " +
                                                 std::to_string(s.height) + "x" + std::to_string(s.width) + " on " + be.device_name() +
                                                 ", which has " + num(have / 1e9) + " GB; try --preset udn-small or --downsample");
  }
  if (!(cfg.output_scale > 0)) cfg.output_scale = output_scale_estimate(be, psf, meas);
  Udn net(be, cfg, s.channels, s.height, s.width);
  obs.note("udn: " + cfg.preset + ", " + std::to_string(cfg.scales) + " scales of " + std::to_string(cfg.down) + " channels (" +
           std::to_string(cfg.skip) + " skip), " + std::to_string(net.parameter_count()) + " parameters, working plane " +
           std::to_string(net.height()) + "x" + std::to_string(net.width()) + ", " + std::to_string(cfg.iters) +
           " Adam steps a frame, lr " + num(cfg.lr) + (cfg.warm_start ? ", warm-started from the previous frame" : ""));
  DiffuserModel A(be, psf, 1);
  const size_t n = size_t(s.channels) * s.plane();
  auto yb = be.alloc(n), rb = be.alloc(n), db = be.alloc(n);
  BufferPtr wb = spec.weights.data.empty() ? nullptr : be.alloc(n);
  BaselineResult res;
  res.rec = Video(s);
  res.iterations = cfg.iters;
  std::vector<float> x(n);
  long steps = 0;
  for (int f = 0; f < s.frames; ++f, ++res.batches) {
    const Video y = meas.frames(f, 1);
    be.upload(*yb, y.data.data());
    // A warm start keeps the weights and Adam's moments: restarting Adam on a fitted network
    // throws it off (its first steps move every weight by about lr; measured on the hydra).
    if (f == 0 || !cfg.warm_start) net.reset(cfg.seed);
    net.set_lr(cfg.lr);  // a rollback in the frame before may have halved it
    UdnFrameFit alg{be, net, A, *yb, *rb, *db, cfg.iters};
    alg.k0 = net.steps();
    if (wb) {
      be.upload(*wb, spec.weights.plane(f, 0));
      alg.weights = View(*wb);
    }
    Video kept = y;  // the values the loss sees (W y)
    if (wb)
      for (size_t i = 0; i < kept.data.size(); ++i) kept.data[i] *= spec.weights.plane(f, 0)[i];
    if (cfg.noise_stop && spec.noise_gain > 0) {
      double sum = 0;
      for (float v : kept.data) sum += std::max(0.f, v);
      alg.floor = 0.5 * spec.noise_gain * sum;
    }
    res.zero_residual += zero_residual(kept);
    // The divergence guard's first "best": the network's own start (its output, half the
    // activation's range everywhere, is often farther from the data than the zero image).
    alg.residual(false);
    const double start = std::max(zero_residual(kept), alg.data_residual());
    auto record = [&](int it, double loss) {
      if (!spec.history) return;
      LossPoint p;
      p.batch = f, p.iteration = it, p.data_residual = loss, p.objective = loss, p.seconds = elapsed();
      if (!spec.truth.data.empty()) {
        Video xe(y.shape);
        be.download(net.image(), xe.data.data());
        score(p, spec.truth.frames(f, 1), xe);
      }
      res.history.push_back(p);
    };
    res.rollbacks += drive_progress(
        alg, "udn frame " + std::to_string(f), cfg.iters, start, guard, obs,
        [&] { return "lr " + num(cfg.lr) + " (--lr); the PSF or the measurements may hold extreme values"; }, record);
    if (alg.iteration() < cfg.iters && !obs.stopped())
      obs.note("udn frame " + std::to_string(f) + ": at the noise floor (" + num(alg.floor) + ") after " +
               std::to_string(alg.iteration()) + " steps");
    steps += alg.iteration();
    // The frame: the network at its unperturbed input.
    alg.residual(false);
    res.residual += alg.data_residual();
    be.download(net.image(), x.data());
    std::copy(x.begin(), x.end(), res.rec.plane(f, 0));
    if (obs.stopped()) {
      res.seconds = elapsed();
      const bool whole = alg.done();
      throw BaselineInterrupted{std::move(res), whole ? f + 1 : f, alg.iteration()};
    }
  }
  res.iterations = int(std::lround(double(steps) / std::max(1, s.frames)));  // the mean steps a frame
  res.seconds = elapsed();
  return res;
}

}  // namespace stinr::pipeline
