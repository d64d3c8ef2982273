#pragma once
// SIGINT, SIGTERM and SIGHUP. install_signal_handlers(), first thing in main, makes each of them
// set interrupt_flag() while the command is one that stops cleanly (reconstruct: the signal is
// pending from the first instruction, so even one in its first milliseconds ends the run with exit
// 130, its lock removed and nothing half-written); for every other command, and for a second
// signal, the default action (the process ends at once, as usual). A signal ignored when stinr
// starts (nohup, a script's background job's SIGINT) stays ignored.
#include <atomic>
#include <string>

namespace stinr::cli {

std::atomic<bool>& interrupt_flag();

void install_signal_handlers();
// Whether signals are kept pending (true from install_signal_handlers until the command is
// known). Turning it off with a signal pending ends the process by that signal now.
void set_signals_cooperative(bool on);

// Error(Interrupted) saying that nothing was written, when a signal is pending: called between
// a run's steps before its method starts (which stops at its own next check).
void stop_if_interrupted(const std::string& when);

// The method's run: signals set the flag (as they do from install_signal_handlers on); kept
// for the scope's callers, it no longer clears a signal that came before it.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

}  // namespace stinr::cli
