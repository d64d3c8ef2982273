#pragma once
#include <string>

#include "core/format.hpp"
#include "inr/inr.hpp"

namespace stinr::pipeline {

// The INR as an algorithm for the drive loop (recon/drive.hpp): its loss as the checked value, its
// state for rollbacks, and a rollback halving both learning rates.
struct InrDriven {
  Inr& inr;
  const InrConfig& cfg;
  void step() { inr.step(); }
  bool done() const { return inr.done(); }
  int iteration() const { return inr.iteration(); }
  double data_residual() {
    loss = inr.loss();
    return loss;
  }
  // The guard's value: the batch's loss relative to its measurements' energy, so that batches of
  // bright and dark frames compare (recon/drive.hpp); from the loss data_residual() just computed.
  // Batches are of different frames, some fitted better than others (a fast object early in a
  // fit): no ratio of two of them is divergence while the fit beats the zero image (1).
  double guard_value() const { return inr.relative(loss); }
  double guard_floor() const { return 1.0; }
  double loss = 0;
  InrState state() const { return inr.state(); }
  void restore(const InrState& s) { inr.restore(s); }
  std::string halve(InrState& s) const {
    s.lr_scale *= 0.5f;
    return "learning rates halved to " + num(cfg.lr_object * s.lr_scale) + " (object) and " + num(cfg.lr_motion * s.lr_scale) +
           " (motion)";
  }
};

}  // namespace stinr::pipeline
