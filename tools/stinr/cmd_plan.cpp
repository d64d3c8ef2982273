// stinr plan --psf FILE --meas DIR|FILE [preprocessing: --bg, --downsample, ...] [--json]: the scene model the
// measurements need (src/plan), with the evidence for each choice.
#include <cstdio>

#include "commands.hpp"
#include "core/json.hpp"
#include "core/preprocess.hpp"
#include "io/dataset.hpp"
#include "options.hpp"
#include "prepare_flags.hpp"
#include "plan/plan.hpp"
#include "plan/plan_json.hpp"

namespace stinr::cli {

void add_plan(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("plan", "Choose the INR's scene model from the measurements (what --preset auto runs)");
  struct Opts {
    std::string psf, meas;
    PrepareFlags prep;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--psf", o->psf, "PSF file (.png, .tif, .npy)")->required();
  cmd->add_option("--meas", o->meas, "Measurements: a folder of frames or one file")->required();
  add_prepare_flags(cmd, o->prep);
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->callback([o, &exit_code] {
    const DataPair d = load_pair(o->psf, o->meas, prepare_options(o->prep));
    warn_about(d, "inr", o->meas);
    const Plan p = make_plan(d.meas, d.saturated);
    if (o->json) {
      std::printf("%s\n", plan_json(p).dump().c_str());
    } else {
      std::printf("plan for %s (%d frame(s) of %dx%d):\n", o->meas.c_str(), d.meas.shape.frames, d.meas.shape.height,
                  d.meas.shape.width);
      for (const auto& r : p.reasons) std::printf("  - %s\n", r.c_str());
    }
    exit_code = 0;
  });
}

}  // namespace stinr::cli
