// The command line: builds the subcommands, parses, maps errors to exit codes (app.hpp).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <string>
#include <vector>
#include <exception>
#include <filesystem>
#include <new>

#include "app.hpp"
#include "interrupt.hpp"
#include "commands.hpp"
#include "checkpoint.hpp"
#include "options.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "io/image_io.hpp"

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

}  // namespace

namespace stinr::cli {

// What went to standard output must have been written: a full disk or /dev/full is a failed
// write (exit 5), not a success with an empty file. A pipe whose reader left (`| head`) is not:
// what stinr would have printed after it closed is dropped.
int stdout_flushed(int code) {
  errno = 0;
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout);
  const int err = errno;
  struct stat st {};
  const bool pipe = ::fstat(STDOUT_FILENO, &st) == 0 && (S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode));
  if (!failed || pipe || code != 0) return code;
  std::fprintf(stderr, "stinr: error: writing to standard output failed (%s); what it holds is incomplete\n",
               std::strerror(err ? err : EIO));
  return 5;
}

// A filesystem error as a user reads it: the path and the system's reason, and where the current
// folder is gone (deleted while stinr ran in it), that.
std::string filesystem_message(const std::filesystem::filesystem_error& e) {
  std::error_code ec;
  (void)std::filesystem::current_path(ec);
  if (ec) return "the current folder no longer exists (deleted while in it?)" +
                 (e.path1().empty() || e.path1().is_absolute() ? std::string()
                                                               : ", so the relative path '" + e.path1().string() + "' names nothing") +
                 ": cd into a folder that exists and run it again";
  return (e.path1().empty() ? std::string() : e.path1().string() + ": ") + e.code().message();
}

int run_cli(const std::vector<std::string>& given) {
  CLI::App app{"stinr: space-time INR reconstruction for DiffuserCam video, on Vulkan or the CPU"};
  app.name("stinr");
  app.require_subcommand(1);
  app.set_version_flag("--version", stinr::version_line(), "Print the version and the commit stinr was built from, and exit");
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
  stinr::cli::add_plan(app, code);
  stinr::cli::add_reconstruct(app, code);
  stinr::cli::add_merge(app, code);
  stinr::cli::add_slurm(app, code);
  stinr::cli::add_eval(app, code);
  stinr::cli::add_montage(app, code);
  stinr::cli::strict_numbers(app);
  stinr::cli::remember_args(given);
  try {
    // A config file is checked before CLI11 opens it: a FIFO would block, /dev/zero never end.
    if (const std::string cfg = stinr::cli::config_file(); !cfg.empty()) stinr::check_input_file(cfg, 1 << 20);
    // Only reconstruct stops cleanly at a signal; any other command ends by it as usual.
    stinr::cli::set_signals_cooperative(std::find(given.begin(), given.end(), "reconstruct") != given.end());
    const bool resume = std::find(given.begin(), given.end(), "reconstruct") != given.end() &&
                        std::any_of(given.begin(), given.end(), [](const std::string& x) { return x.rfind("--resume", 0) == 0; });
    if (resume) {
      const stinr::cli::ResumeCommandLine r = stinr::cli::resume_command_line(given);
      stinr::cli::remember_args(r.recorded);
      std::vector<std::string> args = r.parse;
      std::reverse(args.begin(), args.end());  // CLI11 takes the arguments in reverse order
      app.parse(args);
    } else {
      std::vector<std::string> args = given;
      std::reverse(args.begin(), args.end());
      app.parse(args);
    }
  } catch (const CLI::CallForHelp& e) {
    return stdout_flushed(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    return stdout_flushed(app.exit(e));
  } catch (const CLI::CallForVersion& e) {
    return stdout_flushed(app.exit(e));
  } catch (const CLI::ParseError& e) {
    return config_aware(app, e);
  } catch (const stinr::SettingError& e) {  // a library setting, named by its flag
    std::fprintf(stderr, "stinr: error: %s\n", stinr::cli::setting_message(e).c_str());
    return e.exit_code();
  } catch (const stinr::Error& e) {
    std::fprintf(stderr, "stinr: error: %s\n", e.what());
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "stinr: error: out of memory\n");
    return 3;
  } catch (const std::filesystem::filesystem_error& e) {  // a path the system refused: the user's to fix
    std::fprintf(stderr, "stinr: error: %s\n", filesystem_message(e).c_str());
    return 2;
  } catch (const std::exception& e) {  // anything else is stinr's own defect
    std::fprintf(stderr, "stinr: error: internal error (a defect of stinr; please report it with the command line): %s\n", e.what());
    return 4;
  }
  return stdout_flushed(code);
}

}  // namespace stinr::cli
