// stinr bench tradeoff [--json] [--plot FILE] [--scenes ...] [--photons ...] [--presets ...]
// The speed/accuracy trade: each INR preset (and `auto`, the plan) on built-in scenes simulated
// at several photon levels, PSNR recorded against wall time along each run, beside FISTA-TV
// (frame by frame, the plan's noise-chosen weight) as one point. Wall time excludes the curve's
// own evaluations. A benchmark, never a test: figures go to docs/benchmarks.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "backend/select.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json.hpp"
#include "core/metrics.hpp"
#include "core/threads.hpp"
#include "pipeline/baselines.hpp"
#include "pipeline/history.hpp"
#include "pipeline/inr_run.hpp"
#include "io/image_io.hpp"
#include "io/montage.hpp"
#include "io/plot.hpp"
#include "io/safe_output.hpp"
#include "options.hpp"
#include "plan/plan.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

namespace stinr::cli {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string t; std::getline(in, t, ',');)
    if (!t.empty()) out.push_back(t);
  return out;
}

struct Run {
  std::string preset, scene, solver;
  double photons = 0;
  std::vector<std::pair<double, double>> curve;  // (seconds, psnr)
  double final_psnr = 0, final_ssim = 0, seconds = 0;
};

}  // namespace

void add_bench_tradeoff(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("tradeoff", "PSNR against wall time for each INR preset and FISTA-TV on built-in scenes");
  struct Opts {
    bool json = false;
    std::string scenes = "hydra,duck,hand", photons = "10,50,1000", presets = "tiny,small,medium,paper,auto";
    std::string plot, device = "cpu";
    std::vector<int> size = {48, 64};
    int frames = 8, steps = 0, points = 12;
    uint64_t seed = 1;
    bool force = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_option("--scenes", o->scenes, "Comma-separated built-in scenes")->capture_default_str();
  cmd->add_option("--photons", o->photons, "Comma-separated max photon levels")->capture_default_str();
  cmd->add_option("--presets", o->presets, "Comma-separated: tiny, small, medium, paper, fast, auto")->capture_default_str();
  cmd->add_option("--size", o->size, "Frame size H W")->expected(2)->capture_default_str();
  cmd->add_option("--frames", o->frames, "Frames per video")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--steps", o->steps, "Steps of the named presets (0: each preset's own; auto keeps the plan's)")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  cmd->add_option("--points", o->points, "Points per curve")->check(CLI::Range(2, 200))->capture_default_str();
  cmd->add_option("--seed", o->seed, "Scene, PSF and noise seed")->capture_default_str();
  cmd->add_option("--plot", o->plot, "Write the curves as a PNG: one panel per scene and photon level");
  cmd->add_flag("--force", o->force, "Replace --plot even when it is not a plot this benchmark wrote");
  cmd->add_option("--device", o->device, "cpu | auto | vulkan | index | name")->capture_default_str();
  cmd->callback([o, &exit_code] {
    const std::vector<std::string> scenes = split(o->scenes), presets = split(o->presets);
    std::vector<double> photons;
    for (const std::string& p : split(o->photons)) {
      char* end = nullptr;
      const double v = std::strtod(p.c_str(), &end);
      if (end == p.c_str() || *end || !(v > 0) || v > 1e9) bad_input("--photons " + p + ": a photon level must be a number in (0, 1e9]");
      photons.push_back(v);
    }
    if (scenes.empty() || presets.empty() || photons.empty()) bad_input("--scenes, --photons and --presets each need a value");
    for (const std::string& p : presets)
      if (p != "auto") inr_preset(p);  // BadInput names an unknown preset
    const int H = o->size[0], W = o->size[1];
    for (const std::string& s : scenes) render_scene(s, 1, 1, H, W, o->seed);  // names and size, before any work
    const std::string plot = o->plot.empty() ? "" : plan_output_file("--plot", o->plot, {config_file()}, "stinr bench tradeoff", o->force, "--force");
    OpenedBackend ob = open_backend({o->device});
    Backend& be = *ob.backend;
    std::vector<Run> runs;
    if (!o->json)
      std::printf("bench tradeoff: %dx%d, %d frames, seed %llu, %s (%s, %d CPU threads)\n%-8s %-6s %8s %-10s %10s %8s %8s\n", H, W,
                  o->frames, (unsigned long long)o->seed, be.kind_name().c_str(), be.device_name().c_str(), cpu_threads(),
                  "scene", "photons", "preset", "solver", "seconds", "PSNR", "SSIM");
    for (const std::string& scene : scenes)
      for (double ph : photons) {
        const Video truth = render_scene(scene, o->frames, 1, H, W, o->seed);
        Simulation sim = simulate(be, truth, microlens_psf(H, W, 1, o->seed), SensorModel{ph, 0, 16}, o->seed + 1);
        const Plan plan = make_plan(sim.sensor.counts);
        Video meas = sim.sensor.counts;
        const float ymax = max_value(meas);
        if (!(ymax > 0)) bad_input("--photons " + num(ph) + ": every simulated measurement is zero");
        for (float& v : meas.data) v /= ymax;
        // As reconstruct --gt scores (pipeline::quality).
        auto score = [&](const Video& x) { return pipeline::quality(truth, x); };
        auto finish = [&](Run& r, const Video& rec) {
          const VideoMetrics m = score(rec);
          r.final_psnr = m.psnr_mean, r.final_ssim = m.ssim_mean;
          if (r.curve.empty() || r.curve.back().first < r.seconds) r.curve.push_back({r.seconds, r.final_psnr});
          std::FILE* to = o->json ? stderr : stdout;  // --json: the rows go to stderr as progress
          std::fprintf(to, "%-8s %-6s %8s %-10s %10.2f %8.2f %8.4f\n", scene.c_str(), num(ph).c_str(), r.preset.c_str(),
                       r.solver.c_str(), r.seconds, r.final_psnr, r.final_ssim);
          std::fflush(to);
          runs.push_back(r);
        };
        auto baseline = [&](Run r, const std::string& method) {
          pipeline::BaselineSpec bs;
          // FISTA-TV frame by frame at the weight for one frame's photons; the plan's own solver
          // (averaged FISTA for a static scene) at the plan's weight.
          bs.method = method, bs.tv = method == "fista" ? plan.warm_start_tv : plan.tv, bs.window = 0;
          const pipeline::BaselineResult b = pipeline::run_baseline(be, sim.psf, meas, bs);
          r.solver = method, r.seconds = b.seconds;
          finish(r, b.rec);
        };
        baseline(Run{"fista-tv", scene, "", ph, {}, 0, 0, 0}, "fista");
        for (const std::string& preset : presets) {
          Run r{preset, scene, "inr", ph, {}, 0, 0, 0};
          if (preset == "auto" && plan.solver != "inr") {
            baseline(r, plan.solver);
            continue;
          }
          pipeline::InrOptions io;
          io.preset = preset, io.seed = o->seed;
          if (preset != "auto" && o->steps > 0) io.iters = o->steps;
          io = pipeline::with_noise_grid(io, plan, o->frames);  // fast: the grid for this noise level
          // The plan's model, window and fitting under auto; the warm start's FISTA-TV counts in
          // the run's time.
          const auto a = Clock::now();
          const pipeline::InrRun run = pipeline::inr_run(be, sim.psf, meas, io, preset == "auto" ? &plan : nullptr, Video());
          const double before = std::chrono::duration<double>(Clock::now() - a).count();
          const int iters = run.config.iterations;
          pipeline::InrHooks hooks;
          // Points spaced evenly in log(steps), from step 10 (or 1) to the last.
          hooks.observe_every = 1;
          const double first = std::min(10, iters), ratio = std::pow(double(iters) / first, 1.0 / (o->points - 1));
          double next = first;
          const auto t0 = Clock::now();
          double paused = -before;
          Video so_far(truth.shape);
          hooks.observe = [&](int step, Inr& inr, int f0) {
            if (step + 1e-9 < next) return;
            while (next <= step + 1e-9) next *= ratio;
            const auto a = Clock::now();
            const Video w = inr.render();
            std::copy(w.data.begin(), w.data.end(), so_far.plane(f0, 0));
            const double t = std::chrono::duration<double>(a - t0).count() - paused;
            r.curve.push_back({t, score(so_far).psnr_mean});
            paused += std::chrono::duration<double>(Clock::now() - a).count();
          };
          const pipeline::InrResult ir = pipeline::run_inr(be, sim.psf, meas, run, hooks);
          r.seconds = std::chrono::duration<double>(Clock::now() - t0).count() - paused;
          finish(r, ir.rec);
        }
      }
    if (o->json) {
      Json js = Json::array();
      for (const Run& r : runs) {
        Json c = Json::array();
        for (const auto& [t, p] : r.curve) c.push(Json::object().set("seconds", t).set("psnr", p));
        js.push(Json::object()
                    .set("preset", r.preset).set("scene", r.scene).set("photons", r.photons).set("solver", r.solver)
                    .set("curve", c).set("final_psnr", r.final_psnr).set("final_ssim", r.final_ssim)
                    .set("seconds_total", r.seconds));
      }
      Json j = Json::object();
      j.set("benchmark", "tradeoff").set("height", H).set("width", W).set("frames", o->frames).set("seed", double(o->seed));
      j.set("backend", be.kind_name()).set("device", be.device_name()).set("cpu_threads", cpu_threads()).set("runs", js);
      std::printf("%s\n", j.dump().c_str());
    }
    if (!plot.empty()) {
      // One panel per (scene, photons): rows are scenes, columns photon levels.
      std::vector<Video> panels;
      for (const std::string& scene : scenes)
        for (double ph : photons) {
          std::vector<PlotSeries> ss;
          int k = 0;
          for (const Run& r : runs) {
            if (r.scene != scene || r.photons != ph) continue;
            PlotSeries s;
            s.label = r.preset + (r.solver != "inr" && r.preset != "fista-tv" ? " (" + r.solver + ")" : "");
            for (const auto& [t, p] : r.curve) s.x.push_back(std::max(t, 1e-3)), s.y.push_back(p);
            s.markers_only = r.solver != "inr";
            s.colour = r.preset == "fista-tv" ? std::array<float, 3>{0, 0, 0} : plot_colour(k++);
            ss.push_back(s);
          }
          panels.push_back(plot_lines(ss, {scene + ", " + num(ph) + " photons", "seconds (log)", "PSNR dB", true, 520, 360}));
        }
      std::vector<std::vector<Tile>> rows;
      for (size_t i = 0; i < scenes.size(); ++i) {
        rows.emplace_back();
        for (size_t j = 0; j < photons.size(); ++j) rows.back().push_back(Tile{&panels[i * photons.size() + j], 0, 1.f});
      }
      write_png(plot, compose_montage(rows), 0, 8, 1.f, "stinr bench tradeoff");
      if (!o->json) std::printf("wrote %s\n", plot.c_str());
    }
    exit_code = 0;
  });
}

}  // namespace stinr::cli
