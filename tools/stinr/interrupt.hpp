#pragma once
// SIGINT and SIGTERM during a long run: while an InterruptScope lives, either signal sets
// interrupt_flag() instead of killing the process, so the run can save its state and exit 130
// (a second signal of either kind ends the process at once, as usual).
#include <atomic>

namespace stinr::cli {

std::atomic<bool>& interrupt_flag();

class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

}  // namespace stinr::cli
