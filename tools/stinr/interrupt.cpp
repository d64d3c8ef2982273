#include "interrupt.hpp"

#include <csignal>

#include "core/error.hpp"

namespace stinr::cli {
namespace {

std::atomic<bool> cooperative{true};
std::atomic<int> pending_signal{0};

void die_by(int sig) {
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void on_signal(int sig) {
  if (!cooperative.load()) return die_by(sig);
  pending_signal.store(sig);
  if (interrupt_flag().exchange(true)) die_by(sig);  // the second one: the default action
}

// A signal the parent set to be ignored stays ignored: nohup's SIGHUP, a non-interactive
// shell's background job's SIGINT, a `trap '' INT` (the convention every program keeps).
void handle(int sig) {
  struct sigaction old {};
  if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) return;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(sig, &sa, nullptr);
}

}  // namespace

std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

void install_signal_handlers() {
  // A closed terminal or ssh session (SIGHUP) is handled as SIGTERM: checkpoint, exit 130.
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) handle(sig);
  // A mask inherited from the parent that blocks them would keep them from stinr for good; one
  // sent before exec is pending, and is delivered here.
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, sig);
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
}

void set_signals_cooperative(bool on) {
  cooperative.store(on);
  if (!on && interrupt_flag().load()) die_by(pending_signal.load() ? pending_signal.load() : SIGTERM);
}

void stop_if_interrupted(const std::string& when) {
  if (interrupt_flag().load())
    throw Error(ErrorKind::Interrupted, "interrupted " + when + "; nothing was written and nothing is left to resume");
}

InterruptScope::InterruptScope() {
  set_signals_cooperative(true);
  install_signal_handlers();
}

InterruptScope::~InterruptScope() = default;

}  // namespace stinr::cli
