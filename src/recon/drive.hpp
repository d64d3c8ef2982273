#pragma once
// One drive loop for the iterative algorithm objects (Fista, Admm: step / done / iteration /
// data_residual), with the divergence guard (recon/divergence.hpp). The loss is computed at
// the guard's check steps (each of the first 10, then every guard.check_every), every
// hooks.loss_every steps and the last. On divergence an algorithm with state() / restore()
// (FISTA) goes back to its last good state with the step halved, at most guard.max_rollbacks
// times; one without (ADMM: no step size to halve, it converges for any penalties, and
// repeating its steps repeats the blow-up) stops at once. Stopping is Error(ErrorKind::Numerics)
// naming hooks.settings(). No I/O.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "core/error.hpp"
#include "core/format.hpp"
#include "recon/divergence.hpp"

namespace stinr {

struct DriveHooks {
  int loss_every = 0;                                   // also compute the loss this often (0: guard only)
  std::function<void(int iteration, double loss)> on_step;  // every step; loss < 0 when not computed
  std::function<void(const std::string&)> on_rollback;     // what happened, in words
  std::function<std::string()> settings;                  // the step or penalties, for the error
  std::function<bool()> stop;                              // asked after every step: true ends the run early
};

// Runs `alg` until done() or hooks.stop(); returns the number of rollbacks. `start`: the loss of the start
// (the zero image's data residual), the first "best".
template <class Alg>
int drive(Alg& alg, const std::string& label, double start, const DivergenceGuard& guard, const DriveHooks& hooks = {}) {
  constexpr bool can_roll_back = requires { alg.state(); };
  int rollbacks = 0;
  double best = start;
  auto good = [&] {
    if constexpr (can_roll_back) return alg.state();
    else return 0;
  }();
  auto settings = [&] { return hooks.settings ? " (" + hooks.settings() + ")" : std::string(); };
  while (!alg.done()) {
    if (hooks.stop && hooks.stop()) break;
    alg.step();
    const int it = alg.iteration();
    const bool shown = hooks.loss_every > 0 && (it % hooks.loss_every == 0 || alg.done());
    if (!(shown || guard.check_at(it) || alg.done())) {
      if (hooks.on_step) hooks.on_step(it, -1);
      continue;
    }
    const double loss = alg.data_residual();
    if (guard.diverged(loss, best)) {
      const std::string what = label + ": data residual " + num(loss) + " at iteration " + std::to_string(it) +
                               (std::isfinite(loss) ? " (more than " + num(guard.explode) + "x the best, " + num(best) + ")" : "");
      if constexpr (can_roll_back) {
        if (rollbacks < guard.max_rollbacks) {
          ++rollbacks;
          good.step_scale *= 0.5f;
          alg.restore(good);
          if (hooks.on_rollback)
            hooks.on_rollback(what + ": back to iteration " + std::to_string(good.k) + " with the step halved to " +
                              num(good.step_scale) + "/L");
          if (hooks.on_step) hooks.on_step(alg.iteration(), -1);
          continue;
        }
        throw Error(ErrorKind::Numerics,
                    what + ": diverged after " + std::to_string(rollbacks) + " rollbacks with halved steps" + settings());
      } else {
        throw Error(ErrorKind::Numerics, what + ": diverged" + settings());
      }
    }
    best = std::min(best, loss);
    if constexpr (can_roll_back) good = alg.state();
    if (hooks.on_step) hooks.on_step(it, shown ? loss : -1);
  }
  return rollbacks;
}

}  // namespace stinr
