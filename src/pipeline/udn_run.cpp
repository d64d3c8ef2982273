#include "pipeline/udn_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "backend/counting_backend.hpp"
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

namespace {

// One frame's device buffers beside the network: the measurements, the residual, its adjoint,
// and the weights (when some values are left out of the loss).
struct FrameBuffers {
  BufferPtr y, r, d, w;
  FrameBuffers(Backend& be, size_t n, bool weighted)
      : y(be.alloc(n)), r(be.alloc(n)), d(be.alloc(n)), w(weighted ? be.alloc(n) : nullptr) {}
};

// The memory budget, before anything is allocated.
void check_udn_memory(Backend& be, const UdnConfig& cfg, const Shape& s, bool weighted) {
  const double need = double(udn_memory_bytes(cfg, s, weighted)), have = double(be.memory_bytes());
  if (have > 0 && need > have)
    throw Error(ErrorKind::OutOfResources, "udn: the " + cfg.preset + " network needs " + num(need / 1e9) + " GB for frames of " +
                                               std::to_string(s.height) + "x" + std::to_string(s.width) + " on " + be.device_name() +
                                               ", which has " + num(have / 1e9) + " GB; try --preset udn-small or --downsample");
}

void say_network(const Observer& obs, const UdnConfig& cfg, const Udn& net) {
  obs.note("udn: " + cfg.preset + ", " + std::to_string(cfg.scales) + " scales of " + std::to_string(cfg.down) + " channels (" +
           std::to_string(cfg.skip) + " skip), " + std::to_string(net.parameter_count()) + " parameters, working plane " +
           std::to_string(net.height()) + "x" + std::to_string(net.width()) + ", " + std::to_string(cfg.iters) +
           " Adam steps a frame, lr " + num(cfg.lr) + (cfg.warm_start ? ", warm-started from the previous frame" : ""));
}

// Frame f's fit: its buffers filled, the network reset unless warm-started, and the stop at the
// noise floor. `kept` gets the values the loss sees (W y).
UdnFrameFit frame_fit(Backend& be, Udn& net, DiffuserModel& A, FrameBuffers& b, const Video& y, int f, const UdnSpec& spec,
                      const UdnConfig& cfg, Video& kept) {
  be.upload(*b.y, y.data.data());
  // A warm start keeps the weights and Adam's moments: restarting Adam on a fitted network
  // throws it off (its first steps move every weight by about lr; measured on the hydra).
  if (f == 0 || !cfg.warm_start) net.reset(cfg.seed);
  net.set_lr(cfg.lr);  // a rollback in the frame before may have halved it
  UdnFrameFit alg{be, net, A, *b.y, *b.r, *b.d, cfg.iters};
  alg.k0 = net.steps();
  if (b.w) {
    be.upload(*b.w, spec.weights.plane(f, 0));
    alg.weights = View(*b.w);
  }
  kept = y;
  if (b.w)
    for (size_t i = 0; i < kept.data.size(); ++i) kept.data[i] *= spec.weights.plane(f, 0)[i];
  if (cfg.noise_stop && spec.noise_gain > 0) {
    double sum = 0;
    for (float v : kept.data) sum += std::max(0.f, v);
    alg.floor = 0.5 * spec.noise_gain * sum;
  }
  return alg;
}

}  // namespace

size_t udn_memory_bytes(const UdnConfig& cfg, const Shape& s, bool weighted) {
  Video psf;
  psf.shape = {1, s.channels, s.height, s.width};
  psf.data.assign(psf.shape.count(), 0.f);
  UdnConfig dry = cfg;
  dry.iters = 1;
  auto counting = make_counting_backend();
  {
    DiffuserModel A(*counting, psf, 1);
    Udn net(*counting, dry, s.channels, s.height, s.width);
    FrameBuffers b(*counting, psf.data.size(), weighted);
    UdnFrameFit alg{*counting, net, A, *b.y, *b.r, *b.d, dry.iters};
    if (b.w) alg.weights = View(*b.w);
    alg.residual(false);
    alg.step();
    (void)alg.data_residual();
  }
  return counting->peak_floats() * sizeof(float);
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
  check_udn_memory(be, cfg, s, !spec.weights.data.empty());
  if (!(cfg.output_scale > 0)) cfg.output_scale = output_scale_estimate(be, psf, meas);
  Udn net(be, cfg, s.channels, s.height, s.width);
  say_network(obs, cfg, net);
  DiffuserModel A(be, psf, 1);
  const size_t n = size_t(s.channels) * s.plane();
  FrameBuffers buffers(be, n, !spec.weights.data.empty());
  BaselineResult res;
  res.rec = Video(s);
  res.iterations = cfg.iters;
  std::vector<float> x(n);
  long steps = 0;
  for (int f = 0; f < s.frames; ++f, ++res.batches) {
    const Video y = meas.frames(f, 1);
    Video kept;  // the values the loss sees (W y)
    UdnFrameFit alg = frame_fit(be, net, A, buffers, y, f, spec, cfg, kept);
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
