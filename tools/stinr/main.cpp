// stinr: space-time implicit neural representations for lensless video.
// Exit codes: 0 success, 1 a self test failed, 2 bad input or usage (nothing touched), 3 out of
// resources or unrecoverable numerics, 4 device failure, 130 interrupted (docs/robustness.md).
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>
#include <exception>
#include <new>

#include "commands.hpp"
#include "checkpoint.hpp"
#include "options.hpp"
#include "core/error.hpp"

namespace {

// A parse error says which config file it came from, when one was given; CLI11 calls every
// config file "INI" and echoes its lines as they are, so a binary file's junk is cut short.
int config_aware(CLI::App& app, const CLI::ParseError& e) {
  const std::string cfg = stinr::cli::config_file();
  const std::string what = e.what();
  const bool from_config = !cfg.empty() && (what.find("INI") != std::string::npos || what.find("onfig") != std::string::npos ||
                                            what.find(cfg) != std::string::npos);
  if (!from_config) {
    app.exit(e);
    return 2;
  }
  std::string clean;
  for (char c : what) clean += (c >= 32 && c < 127) ? c : '?';
  if (clean.size() > 300) clean = clean.substr(0, 300) + "...";
  for (std::string from : {std::string("INI file"), std::string("INI")}) {
    for (size_t p; (p = clean.find(from)) != std::string::npos;) clean.replace(p, from.size(), "config file");
  }
  std::fprintf(stderr, "stinr: error: config file %s: %s\n", cfg.c_str(), clean.c_str());
  return 2;
}

// `reconstruct --resume DIR [--device D]`: the command line becomes the one the checkpoint was
// made with (DIR.checkpoint/args.txt), plus --resume DIR (and --device D, when given).
std::vector<std::string> resume_command_line(const std::vector<std::string>& a) {
  auto at = std::find(a.begin(), a.end(), "--resume");
  std::string dir, device;
  bool has_device = false;
  std::vector<std::string> others;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] == "--resume" && i + 1 < a.size()) dir = a[++i];
    else if (a[i].rfind("--resume=", 0) == 0) dir = a[i].substr(9);
    else if (a[i] == "--device" && i + 1 < a.size()) device = a[++i], has_device = true;
    else if (a[i] != "reconstruct") others.push_back(a[i]);
  }
  (void)at;
  if (dir.empty()) throw stinr::Error(stinr::ErrorKind::BadInput, "--resume needs the output folder of the run to continue");
  if (!others.empty())
    throw stinr::Error(stinr::ErrorKind::BadInput, "--resume " + dir + ": the other options come from the checkpoint; only "
                                                   "--device may be given (got " + others.front() + ")");
  std::vector<std::string> stored = stinr::cli::read_checkpoint_args(dir);
  if (has_device)
    for (size_t i = 0; i + 1 < stored.size(); ++i)
      if (stored[i] == "--device") stored.erase(stored.begin() + long(i), stored.begin() + long(i) + 2);
  stinr::cli::remember_args(stored);
  if (has_device) stored.insert(stored.end(), {"--device", device});
  stored.insert(stored.end(), {"--resume", dir});
  return stored;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"stinr: space-time INR reconstruction for DiffuserCam video, on Vulkan or the CPU"};
  app.require_subcommand(1);
  // Any option can come from a file: TOML or INI, a [subcommand] section per subcommand
  // (e.g. [reconstruct] tv = 1e-3). Options given on the command line win.
  app.set_config("--config", "", "Read options from a TOML/INI file");
  app.allow_config_extras(CLI::config_extras_mode::error);  // an unknown key is an error, not ignored
  int code = 0;
  stinr::cli::add_info(app, code);
  stinr::cli::add_selftest(app, code);
  stinr::cli::add_demo(app, code);
  stinr::cli::add_forward(app, code);
  stinr::cli::add_bench(app, code);
  stinr::cli::add_simulate(app, code);
  stinr::cli::add_reconstruct(app, code);
  stinr::cli::add_eval(app, code);
  stinr::cli::add_montage(app, code);
  stinr::cli::remember_command_line(argc, argv);
  try {
    const std::vector<std::string> given(argv + 1, argv + argc);
    const bool resume = std::find(given.begin(), given.end(), "reconstruct") != given.end() &&
                        std::any_of(given.begin(), given.end(), [](const std::string& x) { return x.rfind("--resume", 0) == 0; });
    if (resume) {
      std::vector<std::string> args = resume_command_line(given);
      std::reverse(args.begin(), args.end());  // CLI11 takes the arguments in reverse order
      app.parse(args);
    } else {
      app.parse(argc, argv);
    }
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return config_aware(app, e);
  } catch (const stinr::Error& e) {
    std::fprintf(stderr, "stinr: error: %s\n", e.what());
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "stinr: error: out of memory\n");
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stinr: error: %s\n", e.what());
    return 4;
  }
  return code;
}
