#pragma once
// Running a helper program (ffmpeg, ffprobe) without a shell: the arguments are passed as they
// are, stdin is /dev/null, and what it prints on stdout and stderr comes back.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace stinr::io {

// The program's path on PATH (or /usr/bin:/bin when PATH is unset); empty when there is none.
std::string find_program(const std::string& name);

struct ProgramOutput {
  int exit_code = -1;  // the exit status; -1 when it did not exit normally (a signal)
  std::string out, err;
  bool out_too_large = false;  // stdout passed max_out bytes (the program was then stopped)
};

// Runs argv (argv[0]: the program's path) to its end. stdout beyond `max_out` bytes stops it
// (out_too_large); stderr keeps its first 64 KiB. BadInput when it cannot be started.
// expect_out: the bytes stdout is expected to hold, reserved up front (0: none).
ProgramOutput run_program(const std::vector<std::string>& argv, size_t max_out, size_t expect_out = 0);

}  // namespace stinr::io
