#pragma once
// The untrained network (src/udn) over a video, frame by frame: each frame's network fitted by
// Adam to 1/2 ||A x - y||^2 through the same DiffuserModel as the other methods, with progress,
// the loss history and interrupts as the frame-by-frame baselines have them. No I/O.
#include <string>

#include "backend/backend.hpp"
#include "core/video.hpp"
#include "pipeline/baselines.hpp"
#include "pipeline/observer.hpp"
#include "pipeline/options.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/divergence.hpp"
#include "udn/udn.hpp"

namespace stinr::pipeline {

// One frame's fit as an algorithm for the drive loop: a step is forward, residual, adjoint,
// backward and Adam; data_residual() is 1/2 ||A x - y||^2 of the last forward pass (its
// perturbed input), read back only when the loop asks. Also `stinr bench recon`'s udn step.
struct UdnFrameFit {
  Backend& be;
  Udn& net;
  DiffuserModel& A;
  const View y, r, dx;
  int iters;
  View weights;          // 0/1 per measurement value (0: saturated, left out of the loss); none when empty
  int k0 = 0;            // the network's Adam steps before this frame (a warm start goes on counting)
  double floor = 0;      // stop once the residual is at most this (0: run every step)
  int check_every = 10;  // steps between the residual checks against it
  double last = 1e300;   // the residual at the last check
  void step() {
    residual();
    if (floor > 0 && (iteration() + 1) % check_every == 0) last = data_residual();
    A.adjoint(r, dx);
    net.backward(dx);
    net.adam_step();
  }
  // r = A net(input) - y.
  void residual(bool perturb = true) {
    net.forward(perturb);
    A.apply(net.image(), r);
    be.axpby({uint32_t(r.count), -1.f, 1.f}, y, r);
    if (weights.count > 0) be.vmul({uint32_t(r.count)}, weights, r);
  }
  bool done() const { return iteration() >= iters || last <= floor; }
  // The divergence guard's rollback: back to a good state with the learning rate halved.
  struct State {
    int k = 0;
    Udn::State net;
    float lr = 0;
  };
  State state() { return {iteration(), net.state(), net.lr()}; }
  void restore(const State& s) {
    net.restore(s.net);
    net.set_lr(s.lr);
    last = 1e300;
  }
  std::string halve(State& s);
  int iteration() const { return net.steps() - k0; }
  double data_residual();
};

// The options into a network configuration: BadInput (SettingError) names a value out of range.
UdnConfig udn_config(const UdnOptions& o);

struct UdnSpec {
  UdnConfig cfg;  // output_scale: set by run_udn from the data when 0
  // The measurements' Poisson gain in their units (variance = gain x mean; plan/plan.hpp's
  // measure_noise scaled like them): with cfg.noise_stop, a frame stops once 1/2 ||A x - y||^2
  // is at most 1/2 gain sum(y), what the noise alone leaves. 0: no stop.
  double noise_gain = 0;
  bool history = false;
  Video truth;    // scores the history when given
  Video weights;  // 0/1 per measurement value (0: saturated, left out of the loss); empty: all count
};

// Bytes of device memory a run on frames of s's shape allocates at its peak: the network, the
// forward model and a frame's buffers, counted by building them and taking a step on a
// CountingBackend (the budget check, before anything is allocated).
size_t udn_memory_bytes(const UdnConfig& cfg, const Shape& s, bool weighted);

// psf: sum 1 per channel; meas: scaled to a maximum of 1. The result as the baselines': rec,
// residual (at the unperturbed input), iterations per frame, batches = frames. An interrupt
// throws BaselineInterrupted with the frames so far.
BaselineResult run_udn(Backend& be, const Video& psf, const Video& meas, const UdnSpec& spec, const Observer& observer = {},
                       const DivergenceGuard& guard = {});

}  // namespace stinr::pipeline
