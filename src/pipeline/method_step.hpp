#pragma once
// One iteration of a method, set up on given measurements, for the benchmarks (`stinr bench
// recon`): the per-method construction lives here, beside the methods, and the caller only
// times step(). Set-up (FISTA's power iteration, ADMM's and Wiener's spectra, the network) is
// done before; warm_up steps are run once (lavapipe compiles each shader at its first dispatch).
#include <functional>
#include <memory>
#include <string>

#include "backend/backend.hpp"
#include "core/video.hpp"
#include "recon/diffuser_model.hpp"

namespace stinr::pipeline {

struct MethodStep {
  std::function<void()> step;
  int warm_up = 2;                 // steps to run before timing
  int max_steps = 1 << 30;         // the most steps worth timing (a UDN step is a whole network's pass)
  std::shared_ptr<void> state;     // what step() works on
};

// fista (fista-avg steps as fista), admm, wiener (one closed-form solve), udn-small | udn-paper
// (one frame's fit). A: the forward model of `frames` frames; y: its measurements there.
// BadInput for another method.
MethodStep method_step(Backend& be, const std::string& method, const Video& psf, DiffuserModel& A, const View& y,
                       int frames, int steps);

}  // namespace stinr::pipeline
