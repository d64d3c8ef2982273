#pragma once
// The state of an INR run between two steps, complete enough that a run resumed from it ends
// bit-identical to one never interrupted. The command line stores it in OUT.checkpoint/
// (tools/stinr/checkpoint.hpp); this is the data only.
#include <cstdint>
#include <vector>

#include "inr/inr.hpp"
#include "pipeline/history.hpp"

namespace stinr::pipeline {

struct InrCheckpoint {
  uint64_t inputs_hash = 0;  // set by the caller: ties the state to the data it came from
  int window_f0 = 0;       // first frame of the window being fitted
  int steps_done = 0;      // steps of the finished windows
  int rollbacks = 0;       // of the run so far
  int window_rollbacks = 0;  // of the window being fitted (the guard's budget is per window)
  double best_loss = 0;    // the divergence guard's best loss in this window (inf: none yet)
  // The finished windows of this run (its first window on): each one's steps, and the data
  // residual of each of their frames in order.
  std::vector<int> window_steps;
  std::vector<double> frame_residuals;
  double plateau_best = 0; // the plateau test's reference loss in this window (inf: none yet)
  int plateau_step = 0;    // and the step it was set at
  double holdout_best = 0; // validation: the lowest held-out loss in this window (inf: none yet),
  int holdout_step = 0;    // its step
  std::vector<float> holdout_params;  // and the parameters there
  InrState state;          // of the window being fitted, taken right after a guard check
  std::vector<float> rec;  // frames of the finished windows, one window after another (frames x channels x H x W)
  std::vector<float> motion;  // their canonical motion fields likewise (frames x 2 x H x W; none without motion)
  std::vector<LossPoint> history;  // the loss history so far
  double seconds = 0;              // of work so far (the history's clock continues from it)
  float output_scale = 0;          // the window's output ceiling as fitted (it may have been widened)
};

}  // namespace stinr::pipeline
