#pragma once
// The divergence guard shared by the iterative methods' drive loops (the INR, FISTA): at fixed
// check steps, a non-finite loss, or one above `explode` x the best seen, is divergence. The
// loop then goes back to the last good state with its step size (learning rates) halved, at
// most `max_rollbacks` times, and otherwise stops with ErrorKind::Numerics (exit 3) naming
// the step. Fixed check steps keep an interrupted-and-resumed run identical to an unbroken one.
#include <cmath>

namespace stinr {

struct DivergenceGuard {
  int check_every = 10;   // steps between loss checks (every step for the first 10)
  double explode = 10;    // x the best loss seen
  int max_rollbacks = 3;

  bool check_at(int iteration) const { return iteration <= 10 || iteration % check_every == 0; }
  bool diverged(double loss, double best) const { return !std::isfinite(loss) || loss > explode * best; }
};

}  // namespace stinr
