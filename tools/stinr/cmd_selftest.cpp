// stinr selftest [--json] [--backend vulkan|cpu] [--device D] [--seed S] [--filter NAME]
// Exit 0 iff every check passes.
#include <cstdio>

#include "backend/cpu_backend.hpp"
#include "backend/select.hpp"
#include "check/selftest.hpp"
#include "commands.hpp"
#include "core/error.hpp"

namespace stinr::cli {

void add_selftest(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("selftest", "Check every kernel against the CPU reference and every operator's adjoint");
  struct Opts {
    bool json = false, quick = false;
    std::string backend, device, filter;
    uint64_t seed = 1;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_option("--backend", o->backend, "Backend under test")->check(CLI::IsMember({"vulkan", "cpu"}));
  cmd->add_option("--device", o->device, "Vulkan device: auto | index | name substring");
  cmd->add_option("--seed", o->seed, "Seed of every random input (a failure replays with the same seed)");
  cmd->add_option("--filter", o->filter, "Only kernels and operators whose name contains this");
  cmd->add_flag("--quick", o->quick, "Skip the 1024x768 operator cases");
  cmd->callback([o, &exit_code] {
    std::string spec = o->device;
    if (o->backend == "cpu") spec = "cpu";
    else if (o->backend == "vulkan" && (spec.empty() || spec == "auto")) spec = "vulkan";
    OpenedBackend ob = open_backend({spec});
    auto ref = make_cpu_backend();
    SelftestOptions so;
    so.seed = o->seed;
    so.filter = o->filter;
    so.large = !o->quick;
    if (!o->json) {
      std::printf("selftest on %s (%s), seed %llu\n", ob.backend->kind_name().c_str(), ob.backend->device_name().c_str(),
                  static_cast<unsigned long long>(o->seed));
      so.progress = [](const std::string& s) { std::printf("%s\n", s.c_str()); std::fflush(stdout); };
    }
    SelftestReport r = run_selftest(*ob.backend, *ref, so);
    if (o->json) std::printf("%s\n", r.json.dump().c_str());
    else std::printf("%s: %d failure(s)\n", r.pass ? "PASS" : "FAIL", r.failures);
    exit_code = r.pass ? 0 : 1;
  });
}

}  // namespace stinr::cli
