#pragma once
// The whole command line as one call, for main() and for the option fuzzer (tools/fuzz).
#include <string>
#include <vector>

namespace stinr::cli {

// Parses `args` (the arguments after the program's name), runs the subcommand and returns the
// exit code: 0 success, 1 a self test failed, 2 bad input or usage (nothing touched), 3 out of
// resources or unrecoverable numerics, 4 device failure, 130 interrupted (docs/robustness.md).
int run_cli(const std::vector<std::string>& args);

}  // namespace stinr::cli
