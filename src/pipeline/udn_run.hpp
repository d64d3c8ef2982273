#pragma once
// The untrained network (src/udn) over a video, frame by frame: each frame's network fitted by
// Adam to 1/2 ||A x - y||^2 through the same DiffuserModel as the other methods, with progress,
// the loss history and interrupts as the frame-by-frame baselines have them. No I/O.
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
  void step() {
    residual();
    A.adjoint(r, dx);
    net.backward(dx);
    net.adam_step();
  }
  // r = A net(input) - y.
  void residual(bool perturb = true) {
    net.forward(perturb);
    A.apply(net.image(), r);
    be.axpby({uint32_t(r.count), -1.f, 1.f}, y, r);
  }
  bool done() const { return net.steps() >= iters; }
  int iteration() const { return net.steps(); }
  double data_residual();
};

// The options into a network configuration: BadInput (SettingError) names a value out of range.
UdnConfig udn_config(const UdnOptions& o);

struct UdnSpec {
  UdnConfig cfg;  // output_scale: set by run_udn from the data when 0
  bool history = false;
  Video truth;    // scores the history when given
};

// psf: sum 1 per channel; meas: scaled to a maximum of 1. The result as the baselines': rec,
// residual (at the unperturbed input), iterations per frame, batches = frames. An interrupt
// throws BaselineInterrupted with the frames so far.
BaselineResult run_udn(Backend& be, const Video& psf, const Video& meas, const UdnSpec& spec, const Observer& observer = {},
                       const DivergenceGuard& guard = {});

}  // namespace stinr::pipeline
