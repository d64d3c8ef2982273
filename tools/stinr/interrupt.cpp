#include "interrupt.hpp"

#include <csignal>

namespace stinr::cli {
namespace {

struct sigaction old_int, old_term, old_hup;

void on_signal(int sig) {
  if (interrupt_flag().exchange(true)) {  // the second one: the default action
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
}

}  // namespace

std::atomic<bool>& interrupt_flag() {
  static std::atomic<bool> flag{false};
  return flag;
}

InterruptScope::InterruptScope() {
  interrupt_flag() = false;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  sigaction(SIGHUP, &sa, &old_hup);  // a closed terminal or ssh session: as SIGTERM (checkpoint, exit 130)
}

InterruptScope::~InterruptScope() {
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  sigaction(SIGHUP, &old_hup, nullptr);
}

}  // namespace stinr::cli
