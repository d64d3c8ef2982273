// stinr demo [--out DIR] [--size N] [--frames F] [--photons P] [--iters N] [--preset NAME]
//   [--device D] [--seed S] [--udn]
// The main job: simulate the built-in hydra (mono, a microlens PSF, Poisson noise), reconstruct
// it with FISTA-TV, averaged FISTA-TV, space-time TV (fista-st, at its rule's weights), with
// --udn also the untrained network (udn-small), and the space-time INR, and write the comparison
// montage (truth | measurement | FISTA-TV | averaged | space-time TV | [UDN |] INR for a few
// frames), the INR's motion
// trajectories, metrics.json (one entry per method), run.json (the settings, backend and INR
// size) and a printed table of PSNR, SSIM and seconds.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "backend/select.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/json.hpp"
#include "core/metrics.hpp"
#include "outputs.hpp"
#include "pipeline/reconstruct.hpp"
#include "progress.hpp"
#include "io/image_io.hpp"
#include "io/montage.hpp"
#include "io/safe_output.hpp"
#include "options.hpp"
#include "plan/plan.hpp"
#include "plan/plan_json.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

namespace stinr::cli {
namespace {

struct Opts {
  std::string out = "stinr-demo", device, preset = "auto";
  bool force = false, udn = false;
  int size = 64, frames = 10;
  std::optional<int> iters;
  double photons = 10;
  uint64_t seed = 1;
};

void add_options(CLI::App* cmd, Opts& o) {
  cmd->add_option("--out", o.out, "Output folder (new, empty, or one stinr made)")->capture_default_str();
  cmd->add_flag("--force", o.force, "Replace an existing non-empty folder stinr did not make");
  cmd->add_option("--size", o.size, "Frame size N (N x N)")->check(CLI::Range(16, 512))->capture_default_str();
  cmd->add_option("--frames", o.frames, "Frames")->check(CLI::Range(2, 200))->capture_default_str();
  cmd->add_option("--photons", o.photons, "Largest noiseless value in photons (Poisson noise)")->capture_default_str();
  add_optional(cmd, "--iters", o.iters, "INR steps (default: the preset's; auto: the plan's)")->check(CLI::Range(1, 1000000));
  cmd->add_option("--preset", o.preset, "INR preset: auto (the plan's model) | fast | paper | medium | small | tiny")->capture_default_str();
  cmd->add_option("--seed", o.seed, "Seed of the scene, PSF, noise and INR")->capture_default_str();
  cmd->add_option("--device", o.device, "auto (the fastest) | cpu | vulkan | index | name");
  cmd->add_flag("--udn", o.udn,
                "Also the untrained deep network (deep image prior, preset udn-small, frame by frame): about 4 more "
                "minutes on 2 CPU cores at the default size (docs/baselines.md)");
}

struct Row {
  std::string method;
  Video rec;
  double seconds;
  VideoMetrics m;
};

// The methods on the simulation: FISTA-TV, averaged FISTA, space-time TV, the UDN (--udn), the INR and its fast
// preset. `inr` gets the INR's whole result (its plan and motion).
std::vector<Row> run_methods(Backend& be, const Simulation& sim, const Opts& o, const pipeline::Observer& obs, pipeline::Result& inr) {
  const Video& meas = sim.sensor.counts;  // as measured: reconstruct() scales them and plans from them
  std::vector<Row> rows;
  pipeline::Options po;
  po.truth = sim.truth;
  po.history = false;
  for (const char* method : {"fista", "fista-avg"}) {
    po.method = method;
    po.fista.iters = 200;
    po.fista.tv = 3e-3f;  // FISTA-TV's best weight at 10 photons on this hydra (docs/inr.md)
    const pipeline::Result r = pipeline::reconstruct(be, sim.psf, meas, po, obs);
    rows.push_back({method, r.frames, r.seconds, *r.quality});
  }
  {  // space-time TV at its rule's weights from the data: what reconstruct --method inr's plan runs
    pipeline::Options ps = po;
    ps.method = "fista-st";
    ps.fista = pipeline::FistaOptions{};
    const pipeline::Result r = pipeline::reconstruct(be, sim.psf, meas, ps, obs);
    rows.push_back({"fista-st", r.frames, r.seconds, *r.quality});
  }
  if (o.udn) {
    po.method = "udn";
    po.udn.seed = o.seed;
    const pipeline::Result r = pipeline::reconstruct(be, sim.psf, meas, po, obs);
    rows.push_back({"udn", r.frames, r.seconds, *r.quality});
  }
  po.method = "inr";
  po.inr.preset = o.preset;
  po.inr.iters = o.iters;
  po.inr.seed = o.seed;
  // Under auto, the plan's model (capacity, encoding, schedule, window), with the Motion MLP on:
  // the demo shows the INR's motion even where the plan alone would pick another solver.
  if (o.preset == "auto") po.inr.motion = true;
  inr = pipeline::reconstruct(be, sim.psf, meas, po, obs);
  if (inr.plan) {
    std::printf("plan (auto): %s; the demo runs the INR with a Motion MLP regardless (reconstruct --method inr would use %s)\n",
                inr.plan->solver == "inr" ? "the INR" : inr.plan->solver.c_str(), inr.plan->solver.c_str());
    std::fflush(stdout);
  }
  rows.push_back({"inr", inr.frames, inr.seconds, *inr.quality});
  // The fast preset beside it (a hash grid; its own schedule and validation), unless it was asked for.
  if (o.preset != "fast") {
    pipeline::Options pf = po;
    pf.inr = pipeline::InrOptions{};
    pf.inr.preset = "fast", pf.inr.seed = o.seed, pf.inr.motion = true, pf.inr.iters = o.iters;
    const pipeline::Result fast = pipeline::reconstruct(be, sim.psf, meas, pf, obs);
    rows.push_back({"inr-fast", fast.frames, fast.seconds, *fast.quality});
  }
  return rows;
}

Json metrics_json(const std::vector<Row>& rows) {
  Json methods = Json::object();
  for (const Row& r : rows) {
    Json m = Json::object();
    m.set("psnr_mean", r.m.psnr_mean).set("ssim_mean", r.m.ssim_mean).set("seconds_total", r.seconds);
    m.set("psnr_static", region_psnr(r.m.static_region)).set("psnr_moving", region_psnr(r.m.moving_region));
    methods.set(r.method, m);
  }
  return methods;
}

Json run_json(const Opts& o, Backend& be, const pipeline::Result& inr) {
  const pipeline::InrResult& ir = *inr.inr;
  Json j = Json::object();
  j.set("scene", "hydra").set("frames", o.frames).set("size", o.size).set("photons", o.photons).set("seed", double(o.seed));
  j.set("backend", be.kind_name()).set("device", be.device_name());
  if (inr.plan) j.set("plan", plan_json(*inr.plan));
  j.set("inr_preset", o.preset).set("inr_steps", ir.steps).set("inr_parameters", double(ir.parameters));
  j.set("inr_seconds_per_step", ir.seconds_per_step);
  return j;
}

// One row per shown frame, each tile scaled to its own maximum, except the reconstructions,
// shown at their least-squares scale to the truth (as they are scored).
Video montage(const Simulation& sim, const std::vector<Row>& rows) {
  const int F = sim.truth.shape.frames;
  std::vector<Video> keep;
  keep.reserve(64);
  std::vector<std::vector<Tile>> tiles;
  for (int f : {0, F / 2, F - 1}) {
    keep.push_back(sim.truth.frames(f, 1));
    std::vector<Tile> row{{&keep.back(), 0, 1.f}};
    keep.push_back(sim.sensor.counts.frames(f, 1));  // each tile at its own maximum
    row.push_back({&keep.back(), 0, 0.f});
    for (const Row& r : rows) {
      keep.push_back(r.rec.frames(f, 1));
      row.push_back({&keep.back(), 0, float(r.m.scale)});
    }
    tiles.push_back(row);
  }
  return compose_montage(tiles);
}

void print_table(const std::vector<Row>& rows, const Opts& o) {
  const int F = o.frames;
  std::printf("\n%-10s %9s %8s %10s %12s %12s\n", "method", "PSNR dB", "SSIM", "seconds", "static dB", "moving dB");
  for (const Row& r : rows)
    std::printf("%-10s %9.2f %8.4f %10.1f %12s %12s\n", r.method.c_str(), r.m.psnr_mean, r.m.ssim_mean, r.seconds,
                region_psnr_text(r.m.static_region).c_str(), region_psnr_text(r.m.moving_region).c_str());
  std::printf("\ndemo: montage (rows: frames 0, %d, %d; columns: truth | measurement | FISTA-TV | averaged | space-time TV | %sINR%s), "
              "trajectories.png, trajectories.csv, metrics.json in %s/\n", F / 2, F - 1, o.udn ? "UDN | " : "",
              rows.back().method == "inr-fast" ? " | INR, fast preset" : "", o.out.c_str());
  if (!o.udn)
    std::printf("demo: add --udn for the untrained deep network (deep image prior) beside them, about 4 minutes more\n");
}

void run(const Opts& o) {
  if (!(o.photons > 0)) bad_input("--photons must be > 0");
  if (o.preset != "auto") inr_preset(o.preset);  // a bad name fails before any work
  const OutputFolder out = plan_output_folder(o.out, {config_file()}, o.force, "stinr demo");
  OpenedBackend ob = open_backend({o.device});
  Backend& be = *ob.backend;
  const int N = o.size, F = o.frames;
  std::printf("demo: hydra, %d frames of %dx%d, %g photons, backend %s (%s)\n", F, N, N, o.photons,
              be.kind_name().c_str(), be.device_name().c_str());
  std::fflush(stdout);  // before the progress lines on stderr
  Video truth = render_scene("hydra", F, 1, N, N, o.seed);
  const Video psf = microlens_psf(N, N, 1, o.seed, MicrolensMask{});
  SensorModel sensor;
  sensor.photons = o.photons;
  const Simulation sim = simulate(be, truth, psf, sensor, o.seed + 1);
  const StderrObserver observer;
  pipeline::Result inr;
  const std::vector<Row> rows = run_methods(be, sim, o, observer.observer(), inr);
  const Json methods = metrics_json(rows), j = run_json(o, be, inr);
  const Video picture = montage(sim, rows);
  publish_folder(out, "{\"made_by\": \"stinr demo\"}\n", [&](const std::string& tmp) {
    write_png(tmp + "/montage.png", picture, 0, 8, 1.f);
    write_trajectories(tmp, *inr.inr);
    write_text(tmp + "/metrics.json", methods.dump() + "\n");  // one entry per method
    write_text(tmp + "/run.json", j.dump() + "\n");            // what was run, and where
  });
  print_table(rows, o);
}

}  // namespace

void add_demo(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("demo", "Simulated hydra reconstructed by FISTA-TV, averaged FISTA (--udn: and the untrained network) and the INR: montage, trajectories, metrics");
  auto o = std::make_shared<Opts>();
  add_options(cmd, *o);
  cmd->callback([o, &exit_code] {
    run(*o);
    exit_code = 0;
  });
}

}  // namespace stinr::cli
