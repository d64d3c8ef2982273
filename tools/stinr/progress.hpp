#pragma once
// Progress of a long loop: on a terminal one line redrawn in place (iteration, loss, it/s, ETA),
// to a pipe or file a plain line every `every` iterations and at the end.
#include <chrono>
#include <string>

namespace stinr::cli {

class Progress {
 public:
  Progress(std::string label, int total, int every);
  // Call after iteration `it` (1-based); loss < 0 means "not measured this time".
  void update(int it, double loss);
  void finish();

 private:
  std::string label_;
  int total_, every_;
  bool tty_;
  double last_loss_ = -1;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace stinr::cli

#include <atomic>
#include <memory>

#include "pipeline/observer.hpp"

namespace stinr::cli {

// The library's progress and notes on stderr: a Progress line per loop (redrawn every tenth of
// it when not a terminal), each note on its own line. Not copyable (the observer refers to it).
class StderrObserver {
 public:
  explicit StderrObserver(const std::atomic<bool>* interrupt = nullptr);
  StderrObserver(const StderrObserver&) = delete;
  StderrObserver& operator=(const StderrObserver&) = delete;
  const pipeline::Observer& observer() const { return o_; }

 private:
  std::unique_ptr<Progress> progress_;
  pipeline::Observer o_;
};

}  // namespace stinr::cli
