// stinr bench tradeoff [--json] [--plot FILE] [--scenes ...] [--photons ...] [--presets ...]
// stinr bench tradeoff --split tune|test [--classes ...] [--psfs ...] [--photons ...] [--standard]
// The speed/accuracy trade: each INR preset (and `auto`, the plan: what `reconstruct --method
// inr` runs) on built-in scenes simulated at several photon levels, or on the procedural scene
// benchmark's cases (quality/cases.hpp), PSNR recorded against wall time along each run, beside
// FISTA-TV frame by frame and averaged FISTA at the plan's weights and fista-st at its defaults as one point each. Every run
// goes through pipeline::reconstruct, planning and warm start in its time; the curve's own
// evaluations are left out. Each case ends with the runs on its Pareto front (final PSNR against
// wall time), the whole with each run's count of fronts. A benchmark, never a test: figures go
// to docs/benchmarks.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "backend/select.hpp"
#include "bench_common.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json.hpp"
#include "core/metrics.hpp"
#include "core/threads.hpp"
#include "pipeline/history.hpp"
#include "pipeline/reconstruct.hpp"
#include "io/dataset.hpp"
#include "io/image_io.hpp"
#include "io/montage.hpp"
#include "io/plot.hpp"
#include "io/safe_output.hpp"
#include "options.hpp"
#include "plan/plan.hpp"
#include "prepare_flags.hpp"
#include "quality/scene_bench.hpp"
#include "quality/summary.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

namespace stinr::cli {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Opts {
  bool json = false, standard = false;
  std::string scenes = "hydra,duck,hand", photons, presets = "tiny,small,medium,paper,auto";
  std::string split, classes, psfs, real_psf;
  std::string plot, csv, device = "auto";
  std::string psf, meas, gt;  // the user's data instead of simulated cases
  PrepareFlags prep;
  std::vector<int> size = {48, 64};
  int frames = 8, steps = 0, points = 12;
  uint64_t seed = 1;
  bool force = false;
};

void add_options(CLI::App* cmd, Opts& o) {
  cmd->add_flag("--json", o.json, "Machine-readable output");
  auto* scenes = cmd->add_option("--scenes", o.scenes, "Comma-separated built-in scenes")->capture_default_str();
  cmd->add_option("--photons", o.photons, "Comma-separated max photon levels (default: 10,50,1000; with --split: every level)");
  cmd->add_option("--presets", o.presets, "Comma-separated: tiny, small, medium, paper, fast, auto")->capture_default_str();
  auto* size = cmd->add_option("--size", o.size, "Frame size H W")->expected(2)->capture_default_str();
  auto* frames = cmd->add_option("--frames", o.frames, "Frames per video")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--steps", o.steps, "Steps of the named presets (0: each preset's own; auto keeps the plan's)")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  cmd->add_option("--points", o.points, "Points per curve")->check(CLI::Range(2, 200))->capture_default_str();
  auto* seed = cmd->add_option("--seed", o.seed, "Scene, PSF, noise and INR seed of the built-in scenes")->capture_default_str();
  auto* split = cmd->add_option("--split", o.split, "Run the scene benchmark's cases of this split (tune, test) instead of built-in scenes");
  cmd->add_option("--classes", o.classes, "With --split: comma-separated scene classes (default: all)")->needs(split);
  cmd->add_option("--psfs", o.psfs, "With --split: comma-separated PSFs among microlens, real8, real16 (default: all)")->needs(split);
  cmd->add_flag("--standard", o.standard, "With --split: only the 72 x 96, 12-frame cases (the time target's size)")->needs(split);
  cmd->add_option("--real-psf", o.real_psf, "With --split: the real DiffuserCam PSF (default: ../shared/data/diffusercam/psf_sample.tif)")
      ->needs(split);
  for (CLI::Option* x : {scenes, size, frames, seed}) split->excludes(x);
  auto* psf = cmd->add_option("--psf", o.psf, "Your PSF: run on your measurements (--meas) against their truth (--gt)");
  auto* meas = cmd->add_option("--meas", o.meas, "With --psf: your measurements (a file or a folder of frames)")->needs(psf);
  auto* gt = cmd->add_option("--gt", o.gt, "With --psf: the true frames the PSNR is measured against")->needs(psf);
  psf->needs(meas)->needs(gt);
  for (CLI::Option* x : {scenes, size, frames, split}) psf->excludes(x);
  add_prepare_flags(cmd, o.prep);
  cmd->add_option("--plot", o.plot, "Write the curves as a PNG: one panel per case");
  cmd->add_option("--csv", o.csv, "Write every run's curve as CSV: a row per point (case, photons, preset, solver, the run's "
                                  "seconds, PSNR, SSIM and front, the point's seconds and PSNR)");
  cmd->add_flag("--force", o.force, "Replace --plot even when it is not a plot this benchmark wrote");
  cmd->add_option("--device", o.device, "auto | cpu | vulkan | index | name")->capture_default_str();
}

// One video to reconstruct: a built-in scene at one photon level, or a benchmark case.
struct Case {
  std::string name;
  double photons = 0;
  Video truth, psf, counts;  // [0, 1]; sum 1 per channel; digital numbers
  Video weights;             // the user's data: 0 at saturated values (empty: all count)
};

// The cases to run, checked before any work and simulated one at a time as they are run.
struct Cases {
  const Opts& o;
  std::vector<double> photons;
  std::vector<quality::BenchCase> bench;
  std::vector<std::string> scenes;
  Video real;
  std::string real_path;

  DataPair user;  // --psf: the user's data
  Video user_truth;

  Cases(const Opts& opts, const std::vector<double>& ph) : o(opts), photons(ph) {
    if (!o.psf.empty()) {
      user = load_pair(o.psf, o.meas, prepare_options(o.prep));
      user_truth = to_unit(read_frames(o.gt));
      if (!(user_truth.shape == user.meas.shape))
        bad_input("--gt " + o.gt + " is " + user_truth.shape.str() + " but the measurements are " + user.meas.shape.str());
    } else if (!o.split.empty()) {
      quality::CaseFilter f;
      f.classes = split_list(o.classes), f.psfs = split_list(o.psfs), f.photons = photons, f.standard_only = o.standard;
      bench = quality::select_cases(o.split, f);
      real_path = real_psf_path(o.real_psf);
      real = load_real_psf(bench, real_path);
    } else {
      scenes = split_list(o.scenes);
      if (scenes.empty() || photons.empty()) bad_input("--scenes and --photons each need a value");
      for (const std::string& s : scenes) render_scene(s, 1, 1, o.size[0], o.size[1], o.seed);  // names and size
    }
  }
  size_t count() const { return !o.psf.empty() ? 1 : o.split.empty() ? scenes.size() * photons.size() : bench.size(); }

  Case make(Backend& be, size_t k) const {
    Case c;
    if (!o.psf.empty()) {
      c.name = o.meas;  // its photons: estimated by the plan, in run()
      c.truth = user_truth, c.psf = user.psf, c.counts = user.meas, c.weights = user.weights;
    } else if (o.split.empty()) {
      const std::string& scene = scenes[k / photons.size()];
      c.photons = photons[k % photons.size()];
      c.name = scene;
      c.truth = render_scene(scene, o.frames, 1, o.size[0], o.size[1], o.seed);
      Simulation sim = simulate(be, c.truth, microlens_psf(o.size[0], o.size[1], 1, o.seed), SensorModel{c.photons, 0, 16}, o.seed + 1);
      c.psf = std::move(sim.psf), c.counts = std::move(sim.sensor.counts);
    } else {
      quality::CaseData d = quality::make_case(be, bench[k], real);
      c.name = d.c.id, c.photons = d.c.photons;
      c.truth = std::move(d.truth), c.psf = std::move(d.psf), c.counts = std::move(d.meas);
    }
    if (!(max_value(c.counts) > 0)) bad_input(c.name + " at " + num(c.photons) + " photons: every simulated measurement is zero");
    return c;
  }
};

struct Run {
  std::string preset, scene, solver;
  double photons = 0;
  std::vector<std::pair<double, double>> curve;  // (seconds, psnr)
  double final_psnr = 0, final_ssim = 0, seconds = 0;
  bool front = false;  // on its case's Pareto front
  std::string failed;  // why the run gave no result (a preset too short for the case: the residual check)
};

// A run is on the front when no other run of its case is at least as fast and as good, and
// strictly one of the two.
void mark_front(std::vector<Run>& runs, size_t first) {
  for (size_t i = first; i < runs.size(); ++i) {
    runs[i].front = runs[i].failed.empty();
    for (size_t j = first; j < runs.size(); ++j) {
      const Run &a = runs[i], &b = runs[j];
      if (j != i && b.failed.empty() && b.seconds <= a.seconds && b.final_psnr >= a.final_psnr &&
          (b.seconds < a.seconds || b.final_psnr > a.final_psnr))
        runs[i].front = false;
    }
  }
}

// The run's final quality, and the curve's last point at its end.
Run finished(Run r, const Case& c, const Video& rec) {
  const VideoMetrics m = pipeline::quality(c.truth, rec);
  r.final_psnr = m.psnr_mean, r.final_ssim = m.ssim_mean;
  if (r.curve.empty() || r.curve.back().first < r.seconds) r.curve.push_back({r.seconds, r.final_psnr});
  return r;
}

// FISTA-TV frame by frame at the weight for one frame's photons, averaged FISTA at the plan's
// weight for the mean of the frames (the plan's solvers for a still scene and at high light),
// and space-time TV (fista-st) at its defaults (its rule's weights, the held-out choice).
void run_baselines(Backend& be, const Case& c, const Plan& plan, std::vector<Run>& runs) {
  for (const std::string method : {"fista", "fista-avg", "fista-st"}) {
    pipeline::Options po;
    po.method = method, po.history = false, po.weights = c.weights;
    if (method != "fista-st") po.fista.tv = method == "fista" ? plan.warm_start_tv : plan.tv;
    const auto t0 = Clock::now();
    const pipeline::Result res = pipeline::reconstruct(be, c.psf, c.counts, po);
    const char* name = method == "fista" ? "fista-tv" : method == "fista-avg" ? "averaged" : "space-time";
    Run r{name, c.name, method, c.photons, {}, 0, 0, since(t0), false};
    runs.push_back(finished(r, c, res.frames));
  }
}

// One INR preset, its curve's points spaced evenly in log(steps) from step 10 (or 1) to the
// run's last; the time spent rendering and scoring them is left out of the curve and the total.
Run run_preset(Backend& be, const Case& c, const Opts& o, const std::string& preset) {
  pipeline::Options po;
  po.method = "inr", po.history = false, po.weights = c.weights;
  po.inr.preset = preset, po.inr.seed = o.split.empty() ? o.seed : 1;  // a benchmark case: the default's seed, as bench scenes
  if (preset != "auto" && o.steps > 0) po.inr.iters = o.steps;
  Run r{preset, c.name, "inr", c.photons, {}, 0, 0, 0, false};
  double next = 0, ratio = 1, paused = 0;
  Video so_far(c.truth.shape);
  const auto t0 = Clock::now();
  po.inr_hooks.observe_every = 1;
  po.inr_hooks.observe = [&](int step, Inr& inr, int f0) {
    const int iters = inr.config().iterations;
    if (next == 0) {
      next = std::min(10, iters);
      ratio = std::pow(double(iters) / next, 1.0 / (o.points - 1));
    }
    if (step + 1e-9 < next) return;
    // The next point past this step (every step when the run has no more points than steps).
    while (ratio > 1 + 1e-9 && next <= step + 1e-9) next *= ratio;
    next = std::max(next, step + 1.0);
    const auto a = Clock::now();
    const Video w = inr.render();
    std::copy(w.data.begin(), w.data.end(), so_far.plane(f0, 0));
    r.curve.push_back({std::chrono::duration<double>(a - t0).count() - paused, pipeline::quality(c.truth, so_far).psnr_mean});
    paused += since(a);
  };
  try {
    const pipeline::Result res = pipeline::reconstruct(be, c.psf, c.counts, po);
    r.seconds = since(t0) - paused;
    r.solver = res.solver;  // auto: the plan's choice
    return finished(r, c, res.frames);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Numerics) throw;
    r.seconds = since(t0) - paused, r.failed = e.what(), r.final_psnr = r.final_ssim = NAN, r.curve.clear();
    return r;
  }
}

void print_rows(std::FILE* rows, const std::vector<Run>& runs, size_t first) {
  for (size_t i = first; i < runs.size(); ++i) {
    const Run& r = runs[i];
    if (!r.failed.empty())
      std::fprintf(rows, "%-36s %-6s %8s %-10s %10.2f failed: %s\n", r.scene.c_str(), num(r.photons).c_str(), r.preset.c_str(),
                   r.solver.c_str(), r.seconds, r.failed.c_str());
    else
      std::fprintf(rows, "%-36s %-6s %8s %-10s %10.2f %8.2f %8.4f %s\n", r.scene.c_str(), num(r.photons).c_str(),
                   r.preset.c_str(), r.solver.c_str(), r.seconds, r.final_psnr, r.final_ssim, r.front ? "yes" : "-");
  }
  std::fflush(rows);
}

// Per run name over the cases: fronts, mean PSNR, median seconds (printed unless --json).
Json summarise(const std::vector<Run>& runs, const std::vector<std::string>& presets, size_t ncases, bool print) {
  std::vector<std::string> names = {"fista-tv", "averaged", "space-time"};
  names.insert(names.end(), presets.begin(), presets.end());
  Json summary = Json::array();
  if (print)
    std::printf("\n%-10s %10s %10s %12s %7s  (%zu case(s); mean PSNR over the runs that gave a result)\n", "run", "on front",
                "mean PSNR", "median s", "failed", ncases);
  for (const std::string& n : names) {
    int fronts = 0, count = 0, failed = 0;
    double psnr = 0;
    std::vector<double> secs;
    for (const Run& r : runs) {
      if (r.preset != n) continue;
      ++count, fronts += r.front, secs.push_back(r.seconds);
      if (r.failed.empty()) psnr += r.final_psnr;
      else ++failed;
    }
    if (count == 0) continue;
    const double mean = count > failed ? psnr / (count - failed) : NAN;
    if (print) {  // a run that failed on every case has no mean: "-", never nan
      char m[32] = "         -";
      if (std::isfinite(mean)) std::snprintf(m, sizeof m, "%10.2f", mean);
      std::printf("%-10s %6d/%-3d %s %12.2f %7d\n", n.c_str(), fronts, count, m, quality::median(secs), failed);
    }
    Json row = Json::object().set("run", n).set("on_front", fronts).set("cases", count).set("failed", failed);
    if (std::isfinite(mean)) row.set("mean_psnr", mean);
    summary.push(row.set("median_seconds", quality::median(secs)));
  }
  return summary;
}

void print_json(const std::vector<Run>& runs, const Json& summary, const Opts& o, Backend& be) {
  Json js = Json::array();
  for (const Run& r : runs) {
    Json c = Json::array();
    for (const auto& [t, p] : r.curve) c.push(Json::object().set("seconds", t).set("psnr", p));
    Json jr = Json::object();
    jr.set("preset", r.preset).set("scene", r.scene).set("photons", r.photons).set("solver", r.solver).set("curve", c);
    if (r.failed.empty()) jr.set("final_psnr", r.final_psnr).set("final_ssim", r.final_ssim);
    else jr.set("failed", r.failed);
    js.push(jr.set("seconds_total", r.seconds).set("on_front", r.front));
  }
  Json j = Json::object();
  j.set("benchmark", "tradeoff");
  if (!o.psf.empty())
    j.set("psf", o.psf).set("meas", o.meas).set("gt", o.gt);
  else if (o.split.empty())
    j.set("height", o.size[0]).set("width", o.size[1]).set("frames", o.frames).set("seed", double(o.seed));
  else
    j.set("split", o.split);
  j.set("backend", be.kind_name()).set("device", be.device_name()).set("cpu_threads", cpu_threads());
  j.set("runs", js).set("summary", summary);
  std::printf("%s\n", j.dump().c_str());
}

// A row per curve point: the run's figures, then the point's; an empty field where a run failed.
void write_csv(const std::string& path, const std::vector<Run>& runs) {
  std::string t = "case,photons,preset,solver,run_seconds,final_psnr,final_ssim,on_front,point_seconds,point_psnr\n";
  auto field = [](const std::string& s) { return s.find_first_of(",\"\n") == std::string::npos ? s : "\"" + s + "\""; };
  for (const Run& r : runs) {
    const std::string head = field(r.scene) + "," + num(r.photons) + "," + r.preset + "," + r.solver + "," + num(r.seconds, 6) + "," +
                             (r.failed.empty() ? num(r.final_psnr, 6) + "," + num(r.final_ssim, 6) : std::string(",")) + "," +
                             (r.front ? "1" : "0") + ",";
    if (r.curve.empty()) t += head + ",\n";
    for (const auto& [sec, psnr] : r.curve) t += head + num(sec, 6) + "," + num(psnr, 6) + "\n";
  }
  write_text(path, t);
}

// One panel per case, in rows of the photon levels' count (built-in scenes) or of three.
void write_plot(const std::string& plot, const std::vector<Run>& runs, const std::vector<std::string>& presets, const Opts& o,
                size_t ncases, size_t nphotons) {
  std::vector<Video> panels;
  for (size_t k = 0, i = 0; k < ncases; ++k) {
    std::vector<PlotSeries> ss;
    const std::string& name = runs[i].scene;
    const double ph = runs[i].photons;
    for (; i < runs.size() && runs[i].scene == name && runs[i].photons == ph; ++i) {
      const Run& r = runs[i];
      if (!r.failed.empty()) continue;
      PlotSeries s;
      s.label = r.preset + (r.preset == "auto" && r.solver != "inr" ? " (" + r.solver + ")" : "");
      for (const auto& [t, p] : r.curve) s.x.push_back(std::max(t, 1e-3)), s.y.push_back(p);
      s.markers_only = r.solver != "inr";
      // One colour per preset in every panel, whichever runs failed.
      const int colour = int(std::find(presets.begin(), presets.end(), r.preset) - presets.begin());
      s.colour = r.preset == "fista-tv"     ? std::array<float, 3>{0, 0, 0}
                 : r.preset == "averaged"   ? std::array<float, 3>{0.5f, 0.5f, 0.5f}
                 : r.preset == "space-time" ? std::array<float, 3>{0.8f, 0.1f, 0.1f}
                                            : plot_colour(colour);
      ss.push_back(s);
    }
    // A benchmark case's id names its photons; the split is in the command.
    const std::string title = !o.split.empty() ? name.substr(o.split.size() + 1) : name + ", " + num(ph, 3) + " photons";
    panels.push_back(plot_lines(ss, {title, "seconds (log)", "PSNR dB", true, 520, 360}));
  }
  const size_t cols = !o.psf.empty() ? 1 : o.split.empty() ? nphotons : std::min<size_t>(3, ncases);
  std::vector<std::vector<Tile>> grid;
  for (size_t k = 0; k < panels.size(); ++k) {
    if (k % cols == 0) grid.emplace_back();
    grid.back().push_back(Tile{&panels[k], 0, 1.f});
  }
  write_png(plot, compose_montage(grid), 0, 8, 1.f, "stinr bench tradeoff");
  if (!o.json) std::printf("wrote %s\n", plot.c_str());
}

void run(const Opts& o) {
  // Everything checked before any work: presets, photon levels, scenes or cases, the PSF, --plot.
  const std::vector<std::string> presets = split_list(o.presets);
  const std::vector<double> photons = parse_photons("--photons", o.photons.empty() && o.split.empty() ? "10,50,1000" : o.photons);
  if (presets.empty()) bad_input("--presets needs a value");
  for (const std::string& p : presets)
    if (p != "auto") inr_preset(p);  // BadInput names an unknown preset
  const Cases cases(o, photons);
  const std::vector<std::string> inputs = {config_file(), cases.real_path, o.psf, o.meas, o.gt, o.prep.dark};
  const std::string plot = o.plot.empty() ? "" : plan_output_file("--plot", o.plot, inputs, "stinr bench tradeoff", o.force, "--force");
  const std::string csv = o.csv.empty() ? "" : plan_output_file("--csv", o.csv, inputs, "stinr bench tradeoff", o.force, "--force");
  if (!plot.empty() && plot == csv) bad_input("--csv " + o.csv + ": the same file as --plot");
  OpenedBackend ob = open_backend({o.device});
  Backend& be = *ob.backend;
  const size_t ncases = cases.count();
  if (!o.json) {
    if (!o.psf.empty())
      std::printf("bench tradeoff: %s through %s against %s, %d frame(s) of %dx%d", o.meas.c_str(), o.psf.c_str(), o.gt.c_str(),
                  cases.user.meas.shape.frames, cases.user.meas.shape.height, cases.user.meas.shape.width);
    else if (o.split.empty())
      std::printf("bench tradeoff: built-in scenes, %dx%d, %d frames, seed %llu", o.size[0], o.size[1], o.frames,
                  (unsigned long long)o.seed);
    else
      std::printf("bench tradeoff: split %s, %zu case(s)", o.split.c_str(), ncases);
    std::printf(", %s (%s, %d CPU threads)\n%-36s %-6s %8s %-10s %10s %8s %8s %s\n", be.kind_name().c_str(), be.device_name().c_str(),
                cpu_threads(), "case", "photons", "preset", "solver", "seconds", "PSNR", "SSIM", "front");
  }
  std::FILE* rows = o.json ? stderr : stdout;  // --json: the rows go to stderr as progress
  std::vector<Run> runs;
  for (size_t k = 0; k < ncases; ++k) {
    Case c = cases.make(be, k);
    const Plan plan = make_plan(c.counts, long(std::count(c.weights.data.begin(), c.weights.data.end(), 0.f)));
    if (!o.psf.empty()) c.photons = plan.noise.photons;  // the user's data: as the plan estimates them
    const size_t first = runs.size();
    run_baselines(be, c, plan, runs);
    for (const std::string& preset : presets) runs.push_back(run_preset(be, c, o, preset));
    mark_front(runs, first);
    print_rows(rows, runs, first);
  }
  const Json summary = summarise(runs, presets, ncases, !o.json);
  if (o.json) print_json(runs, summary, o, be);
  if (!plot.empty()) write_plot(plot, runs, presets, o, ncases, photons.size());
  if (!csv.empty()) {
    write_csv(csv, runs);
    if (!o.json) std::printf("wrote %s\n", csv.c_str());
  }
}

}  // namespace

void add_bench_tradeoff(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("tradeoff", "PSNR against wall time for each INR preset, FISTA-TV and averaged FISTA on built-in "
                                               "scenes or the scene benchmark's cases, with each case's Pareto front");
  auto o = std::make_shared<Opts>();
  add_options(cmd, *o);
  cmd->callback([o, &exit_code] {
    run(*o);
    exit_code = 0;
  });
}

}  // namespace stinr::cli
