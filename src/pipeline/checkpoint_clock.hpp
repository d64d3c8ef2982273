#pragma once
// When a run's next checkpoint is due: every `every` iterations when given (0: never), else
// every `seconds` of work. The INR's windows and fista-st's share it.
#include <chrono>
#include <optional>

namespace stinr::pipeline {

struct CheckpointClock {
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  int last_it = 0;
  bool due(int it, std::optional<int> every, double seconds) const {
    const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count();
    return every ? *every > 0 && it - last_it >= *every : since >= seconds;
  }
  void reset(int it) {
    last = std::chrono::steady_clock::now();
    last_it = it;
  }
};

}  // namespace stinr::pipeline
