#pragma once
// One drive loop for every iterative algorithm object (Fista, Admm, and the INR through its
// adapter in pipeline/inr_run.cpp): step / done / iteration / data_residual, with the
// divergence guard (recon/divergence.hpp). The loss is computed at the guard's check steps
// (each of the first 10, then every guard.check_every), every hooks.loss_every steps and the
// last. An algorithm may give the guard another value than its data residual (guard_value(),
// and guard_floor(), below which a finite value is never divergence). On divergence an algorithm with state() / restore() goes back to its last good state
// with the step halved (its halve(state) when it has one: the INR halves its learning rates), at
// most guard.max_rollbacks times in all; one without (ADMM: no step size to halve, it converges
// for any penalties, and repeating its steps repeats the blow-up) stops at once. Stopping is
// Error(ErrorKind::Numerics) naming hooks.settings(). No I/O.
//
// drive() runs the loop to the end; Driver runs it one step at a time, for callers that do more
// between steps (the INR's validation, checkpoints and early stops), and says what the step did.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/format.hpp"
#include "recon/divergence.hpp"

namespace stinr {

struct DriveHooks {
  int loss_every = 0;                                   // also compute the loss this often (0: guard only)
  std::function<void(int iteration, double loss)> on_step;  // every step; loss < 0 when not computed
  std::function<void(const std::string&)> on_rollback;     // what happened, in words
  std::function<std::string()> settings;                  // the step or penalties, for the error
  std::function<bool()> stop;                              // asked before every step: true ends the run early
  std::string loss_name = "data residual";                 // what data_residual() is, in messages
  std::string halved = "steps";                            // what a rollback halves, in the final error
};

// The state an algorithm can be rolled back to (int: none).
template <class Alg, bool = requires(Alg& a) { a.state(); }>
struct DriveState {
  using type = int;
};
template <class Alg>
struct DriveState<Alg, true> {
  using type = decltype(std::declval<Alg&>().state());
};

template <class Alg>
class Driver {
  static constexpr bool can_roll_back = requires(Alg& a) { a.state(); };
  using State = typename DriveState<Alg>::type;

 public:
  // start: the loss of the start (the zero image's data residual), the first "best";
  // rollbacks_before: rollbacks already spent on this run (a resumed or windowed one).
  Driver(Alg& alg, std::string label, double start, const DivergenceGuard& guard, const DriveHooks& hooks,
         int rollbacks_before = 0)
      : alg_(alg), label_(std::move(label)), guard_(guard), hooks_(hooks), best_(start), rollbacks_(rollbacks_before) {
    if constexpr (can_roll_back) good_ = alg_.state();
  }

  // One step and, where due, its check. False (and no step) when the run is done or hooks.stop().
  bool advance() {
    checked_ = shown_ = rolled_back_ = false;
    if (alg_.done() || (hooks_.stop && hooks_.stop())) return false;
    alg_.step();
    const int it = alg_.iteration();
    shown_ = hooks_.loss_every > 0 && (it % hooks_.loss_every == 0 || alg_.done());
    if (!(shown_ || guard_.check_at(it) || alg_.done())) {
      shown_ = false;
      if (hooks_.on_step) hooks_.on_step(it, -1);
      return true;
    }
    loss_ = alg_.data_residual();
    // What the guard compares: data_residual(), or the algorithm's guard_value() when it has one
    // (the INR's loss relative to its batch's energy: its batches hold different frames).
    double g = loss_, floor = 0;
    if constexpr (requires(Alg& a) { a.guard_value(); }) g = alg_.guard_value();
    // Below the algorithm's guard_floor() (when it has one) a finite value is never divergence.
    if constexpr (requires(Alg& a) { a.guard_floor(); }) floor = alg_.guard_floor();
    if (guard_.diverged(g, best_) && !(std::isfinite(g) && g <= floor)) {
      const std::string what = label_ + ": " + hooks_.loss_name + " " + num(loss_) + " at iteration " + std::to_string(it) +
                               (std::isfinite(g) ? " (" + (g != loss_ ? "relative to its frames' energy " + num(g) + ", " : std::string()) +
                                                       "more than " + num(guard_.explode) + "x the best, " + num(best_) + ")"
                                                 : "");
      if constexpr (can_roll_back) {
        if (rollbacks_ < guard_.max_rollbacks) {
          ++rollbacks_;
          const std::string how = halve();
          alg_.restore(good_);
          rolled_back_ = true, shown_ = false;
          if (hooks_.on_rollback) hooks_.on_rollback(what + ": back to iteration " + std::to_string(good_.k) + " with " + how);
          if (hooks_.on_step) hooks_.on_step(alg_.iteration(), -1);
          return true;
        }
        throw Error(ErrorKind::Numerics, what + ": diverged after " + std::to_string(rollbacks_) + " rollbacks with halved " +
                                             hooks_.halved + settings());
      } else {
        throw Error(ErrorKind::Numerics, what + ": diverged" + settings());
      }
    }
    best_ = std::min(best_, g);
    if constexpr (can_roll_back) good_ = alg_.state();
    checked_ = true;
    if (hooks_.on_step) hooks_.on_step(it, shown_ ? loss_ : -1);
    return true;
  }

  int rollbacks() const { return rollbacks_; }
  double best() const { return best_; }
  // Of the last advance(): the loss was computed and passed the guard (loss() its value; shown:
  // a loss_every step or the last), or the guard rolled the algorithm back to good().
  bool checked() const { return checked_; }
  bool shown() const { return shown_; }
  bool rolled_back() const { return rolled_back_; }
  double loss() const { return loss_; }
  const State& good() const { return good_; }

 private:
  // The step (or what the algorithm has instead) of good_ halved; what it is now, in words.
  std::string halve() {
    if constexpr (requires { alg_.halve(good_); }) {
      return alg_.halve(good_);
    } else {
      good_.step_scale *= 0.5f;
      return "the step halved to " + num(good_.step_scale) + "/L";
    }
  }
  std::string settings() const { return hooks_.settings ? " (" + hooks_.settings() + ")" : std::string(); }

  Alg& alg_;
  std::string label_;
  const DivergenceGuard& guard_;
  const DriveHooks& hooks_;
  double best_, loss_ = 0;
  int rollbacks_;
  bool checked_ = false, shown_ = false, rolled_back_ = false;
  State good_{};
};

// Runs `alg` until done() or hooks.stop(); returns the number of rollbacks. `start`: the loss of
// the start (the zero image's data residual), the first "best".
template <class Alg>
int drive(Alg& alg, const std::string& label, double start, const DivergenceGuard& guard, const DriveHooks& hooks = {}) {
  Driver<Alg> d(alg, label, start, guard, hooks);
  while (d.advance()) {
  }
  return d.rollbacks();
}

}  // namespace stinr
