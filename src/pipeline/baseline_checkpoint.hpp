#pragma once
// The state of a fista-st run between two iterations, complete enough that a run resumed from
// it ends bit-identical to one never interrupted: the finished windows' frames and the FISTA
// state of the window being fitted. The data only: run/checkpoint_file.hpp stores it, the command
// line in OUT.checkpoint/ and the Python module in its checkpoint file.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "pipeline/history.hpp"
#include "recon/fista.hpp"

namespace stinr::pipeline {

struct BaselineCheckpoint {
  uint64_t inputs_hash = 0;  // set by the caller: ties the state to the data it came from
  float tv = 0;              // the run's weight (its held-out choice's: a resume does not choose again)
  int window = 0;            // the window being fitted (its place among the run's windows)
  int rollbacks = 0;         // of the run so far
  int window_rollbacks = 0;  // of the window being fitted
  double best_loss = 0;      // the divergence guard's best loss in this window
  double residual = 0, zero_residual = 0;  // sums over the finished windows
  std::vector<float> rec;    // the finished windows' frames, one window after another
  FistaState state;          // of the window being fitted at a checked iteration (x empty: not begun)
  std::vector<LossPoint> history;
  double seconds = 0;        // of work so far (the history's clock continues from it)
};

struct BaselineHooks {
  std::function<void(BaselineCheckpoint)> checkpoint;  // takes each checkpoint (null: none)
  std::optional<int> checkpoint_every;  // iterations over the whole run (0: never); none: about every checkpoint_seconds
  double checkpoint_seconds = 60;
  const BaselineCheckpoint* resume = nullptr;  // continue from this state
};

}  // namespace stinr::pipeline
