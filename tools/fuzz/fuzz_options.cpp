// libFuzzer target for option and config parsing: each input is a command line, one argument
// per line, optionally followed by a line "%%config" and a config file's text, which is then
// passed as --config. The subcommand is one of those that need input files (reconstruct, eval,
// montage, plan; forward and simulate run on built-in data without any), so a fuzzed command line is refused before any work: anything but
// exit 0 (help) or 2 (bad input or usage) is a finding, as is a crash. Built and run by
// tools/fuzz/run.sh (-close_fd_mask=3 keeps the messages out of the log).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app.hpp"

namespace {
FILE* report = stderr;  // libFuzzer closes stderr (-close_fd_mask=2) after LLVMFuzzerInitialize
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const int fd = dup(2);
  if (fd >= 0) report = fdopen(fd, "w");
  if (!report) report = stderr;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* commands[] = {"reconstruct", "eval", "montage", "plan"};
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::vector<std::string> args{commands[data[0] % 4]};
  const size_t cut = text.find("%%config\n");
  const std::string line_part = text.substr(0, cut);
  for (size_t at = 0; at <= line_part.size() && args.size() < 32;) {
    const size_t nl = line_part.find('\n', at);
    const std::string a = line_part.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
    if (!a.empty()) args.push_back(a);
    if (nl == std::string::npos) break;
    at = nl + 1;
  }
  std::string cfg;
  if (cut != std::string::npos) {
    cfg = "/tmp/stinr_fuzz_cfg_" + std::to_string(getpid()) + ".toml";
    FILE* f = std::fopen(cfg.c_str(), "wb");
    if (!f) return 0;
    const std::string body = text.substr(cut + 9);
    std::fwrite(body.data(), 1, body.size(), f);
    std::fclose(f);
    args.push_back("--config");
    args.push_back(cfg);
  }
  const int rc = stinr::cli::run_cli(args);
  if (!cfg.empty()) std::remove(cfg.c_str());
  if (rc != 0 && rc != 2) {
    std::fprintf(report, "fuzz_options: exit %d, expected 0 or 2, for:", rc);
    for (const auto& a : args) std::fprintf(report, " '%s'", a.c_str());
    std::fprintf(report, "\n");
    std::fflush(report);
    std::abort();
  }
  return 0;
}
