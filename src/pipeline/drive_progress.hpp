#pragma once
// drive (recon/drive.hpp) with the observer's progress, its interrupt, and a loss measured every
// 1/20 of the run: the loop of the frame-by-frame methods (pipeline/baselines.cpp,
// pipeline/udn_run.cpp).
#include <algorithm>
#include <functional>
#include <string>

#include "pipeline/observer.hpp"
#include "recon/divergence.hpp"
#include "recon/drive.hpp"

namespace stinr::pipeline {

// `measured` is called with each measured loss (the history), `after` after every step (a
// checkpoint at a checked one); returns the rollbacks, counting `rollbacks_before` (a resumed
// run's: the guard's budget is the whole run's).
template <class Alg>
int drive_progress(Alg& alg, const std::string& label, int iters, double start, const DivergenceGuard& guard,
                   const Observer& obs, std::function<std::string()> settings,
                   const std::function<void(int, double)>& measured,
                   const std::function<void(const Driver<Alg>&)>& after = {}, int rollbacks_before = 0) {
  const Progress progress(obs, label, iters);
  DriveHooks hooks;
  hooks.loss_every = std::max(1, iters / 20);
  hooks.on_step = [&](int it, double loss) {
    if (loss >= 0 && measured) measured(it, loss);
    progress.step(it, loss);
  };
  hooks.on_rollback = [&](const std::string& what) { obs.note(what); };
  hooks.settings = std::move(settings);
  if (obs.interrupt) hooks.stop = [&obs] { return obs.stopped(); };
  Driver<Alg> d(alg, label, start, guard, hooks, rollbacks_before);
  while (d.advance())
    if (after) after(d);
  return d.rollbacks();
}

}  // namespace stinr::pipeline
