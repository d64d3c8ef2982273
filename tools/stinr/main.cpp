// stinr: space-time implicit neural representations for lensless video.
// Exit codes: 0 success, 1 a self test failed, 2 bad input or usage (nothing touched), 3 out of
// resources or unrecoverable numerics, 4 device failure, 5 an output could not be written, 130
// interrupted (docs/robustness.md).
#include <csignal>
#include <string>
#include <vector>

#include "app.hpp"
#include "interrupt.hpp"

int main(int argc, char** argv) {
  // SIGINT, SIGTERM and SIGHUP kept pending from the first instruction, until the command is
  // known: a reconstruct interrupted in its first milliseconds still exits 130 with nothing left.
  stinr::cli::install_signal_handlers();
  // A closed pipe on stdout or stderr (`stinr ... | head -1`) must not end the work: writes to
  // it fail quietly (EPIPE) and the run goes on to publish its outputs.
  std::signal(SIGPIPE, SIG_IGN);
  // Over the file size limit (ulimit -f) a write fails with EFBIG, reported as a write error
  // (exit 5) with its temporaries removed, instead of SIGXFSZ killing the process mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  return stinr::cli::run_cli(std::vector<std::string>(argv + (argc > 0 ? 1 : 0), argv + argc));
}
