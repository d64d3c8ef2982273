#pragma once
// One window of run_inr (pipeline/inr_run.cpp): its warm start, the INR driven to its end or an
// early stop with checkpoints, validation and the history, and a fit again with a wider output
// ceiling when the fit reached it. Internal to pipeline.
#include <chrono>

#include "pipeline/inr_run.hpp"
#include "pipeline/inr_services.hpp"

namespace stinr::pipeline {

// What run_inr carries from window to window: the result so far, the clock (seconds of work
// before a resume continue), and the checkpoint clock.
struct RunState {
  using Clock = std::chrono::steady_clock;
  InrResult res;
  double seconds_before = 0;
  Clock::time_point t0 = Clock::now();
  CheckpointClock checkpoints;
  double elapsed() const { return seconds_before + std::chrono::duration<double>(Clock::now() - t0).count(); }
};

// Everything one window's fit reads.
struct WindowInputs {
  Backend& be;
  const Video& psf;
  const InrSpec& spec;
  const InrHooks& hooks;
  const Observer& obs;
  const DivergenceGuard& guard;
};

// Window `index` of the video, [f0, f0 + y.frames): its frames, motion and per-frame residuals
// go into st.res.parts, its steps and rollbacks into the sums; cfg's output scale is the one it
// ended with. `resume`: this window's checkpoint, or null.
void fit_window(const WindowInputs& in, const Video& y, int index, int f0, const InrCheckpoint* resume, InrConfig& cfg,
                RunState& st);

}  // namespace stinr::pipeline
