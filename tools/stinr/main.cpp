// stinr: space-time implicit neural representations for lensless video.
// Exit codes: 0 success, 2 bad input or usage, 3 out of resources, 4 device failure.
#include <cstdio>
#include <exception>
#include <new>

#include "commands.hpp"
#include "core/error.hpp"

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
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
