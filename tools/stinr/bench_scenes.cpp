// stinr bench scenes --split tune|test --out DIR [--classes ...] [--photons ...] [--psfs ...]
//                    [--part K/N] [--variant NAME --set OPTION=VALUE ...] [--real-psf FILE]
// stinr bench scenes --summary DIR [--variant NAME]
// The procedural scene benchmark (docs/quality.md): each case of the split simulated, FISTA-TV
// and averaged FISTA-TV at their best weights (chosen on the truth), and stinr's default
// (`reconstruct --method inr`, the plan; a variant with --set), scored against the truth. DIR is
// a work folder the benchmark fills case by case and comes back to: a case already there is
// not run again (baselines and each variant apart), so an interrupted run continues and a new
// variant reuses the baselines. A benchmark, never a test.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "backend/select.hpp"
#include "bench_common.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json.hpp"
#include "core/threads.hpp"
#include "io/image_io.hpp"
#include "io/montage.hpp"
#include "io/safe_output.hpp"
#include "options.hpp"
#include "pipeline/option_names.hpp"
#include "pipeline/option_table.hpp"
#include "quality/scene_bench.hpp"
#include "quality/summary.hpp"
#include "plan/plan_json.hpp"
#include "sim/procedural.hpp"

namespace stinr::cli {
namespace {
namespace fs = std::filesystem;

// The montage of a case: rows are the first, middle and last frames; columns truth, the first
// measurement frame's scale for the measurement, FISTA-TV and averaged FISTA at their best
// weights, and the variant.
void write_case_montage(const std::string& path, const quality::CaseData& d, const Video& fista, const Video& avg,
                        const Video& variant) {
  const int F = d.c.frames;
  std::vector<std::vector<Tile>> rows;
  const float mscale = max_value(d.meas) > 0 ? 1.f / max_value(d.meas) : 1.f;
  for (int f : {0, F / 2, F - 1}) {
    rows.push_back({Tile{&d.truth, f, 1.f}, Tile{&d.meas, f, mscale}, Tile{&fista, f, 0}, Tile{&avg, f, 0}, Tile{&variant, f, 0}});
    // One scale per method for all its frames, so brightness changes over time show.
    for (size_t k = 2; k < rows.back().size(); ++k) {
      const float m = max_value(*rows.back()[k].video);
      rows.back()[k].scale = m > 0 ? 1.f / m : 1.f;
    }
  }
  write_png(path, compose_montage(rows), 0, 8, 1.f);
}

struct Opts {
  std::string split = "tune", out, summary, classes, photons, psfs, part = "1/1", variant = "default", real_psf, device = "cpu";
  std::string method = "inr";
  std::string beside;  // --summary: a second variant beside the first
  bool st_grid = false, no_variant = false, grid_split = true;
  std::string grid_mu;  // --st-grid-mu LIST
  std::vector<std::string> sets;
  bool montages = true, baselines = true, plan_only = false;
  std::string export_dir;
};

void add_options(CLI::App* cmd, Opts& o) {
  cmd->add_option("--split", o.split, "tune (defaults are chosen on it) or test (reported as it falls)")->capture_default_str();
  cmd->add_option("--out", o.out, "Work folder: new, or one this benchmark made (finished cases are kept and skipped)");
  cmd->add_option("--summary", o.summary, "Print the summary of a work folder's cases (with --variant) and run nothing");
  cmd->add_option("--beside", o.beside, "--summary: a second variant's runs beside --variant's (its rows, means and targets)");
  cmd->add_option("--classes", o.classes, "Comma-separated scene classes (default: all)");
  cmd->add_option("--photons", o.photons, "Comma-separated photon levels among 10, 50, 200, 1000 (default: all)");
  cmd->add_option("--psfs", o.psfs, "Comma-separated PSFs among microlens, real8, real16 (default: all; real ones need the real PSF)");
  cmd->add_option("--part", o.part, "Run only part K of N of the selected cases (K/N, cases dealt round-robin)")->capture_default_str();
  cmd->add_option("--variant", o.variant, "Name of the run of --method inr being measured (default: stinr's defaults)")->capture_default_str();
  cmd->add_option("--method", o.method, "The variant's method (default inr: the plan); fista-st, fista, ... run that method instead")
      ->capture_default_str();
  cmd->add_option("--set", o.sets, "OPTION=VALUE for the variant (the method's options by their Python names); repeatable");
  cmd->add_flag("!--st-grid-joint-only", o.grid_split, "--st-grid: the joint norm's lines only (not the split norm's)");
  cmd->add_option("--st-grid-mu", o.grid_mu,
                  "--st-grid: only the joint norm's lines at these comma-separated temporal weights, into cases/ID.st_grid_mu.json");
  cmd->add_flag("--no-variant", o.no_variant, "Run no variant (with --st-grid: the baselines and the grid only)");
  cmd->add_flag("--st-grid", o.st_grid,
                "Also run fista-st over its grid of weights (cases/ID.st_grid.json: the space-time rule's tuning data)");
  cmd->add_flag("!--no-baselines", o.baselines, "Skip the FISTA-TV sweeps (the summary then needs them from an earlier run)");
  cmd->add_flag("!--no-montages", o.montages, "Do not write a montage per case");
  cmd->add_option("--export", o.export_dir,
                  "Write each selected case as `stinr simulate` would (EXPORT/ID/{gt,meas}/, psf.png) and run nothing, for "
                  "`stinr reconstruct` on one case");
  cmd->add_flag("--plan-only", o.plan_only, "Only simulate each case and make its plan (cases/ID.plan.json): the motion tests' evidence");
  cmd->add_option("--real-psf", o.real_psf, "The real DiffuserCam PSF (default: ../shared/data/diffusercam/psf_sample.tif when present)");
  cmd->add_option("--device", o.device, "cpu | auto | vulkan | index | name")->capture_default_str();
}

// --summary DIR: the summary of a work folder's cases of one variant.
void print_summary(const Opts& o) {
  std::vector<Json> records;
  const std::string dir = o.summary + "/cases";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) bad_input("--summary " + o.summary + ": holds no cases/ folder of a scene benchmark");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  // Each case's record of the variant, or of its failure (in no table: each is a miss of every target).
  const std::string done = "." + o.variant + ".json", failed_suffix = "." + o.variant + ".failed.json";
  std::string failed;
  for (const std::string& f : files) {
    if (f.ends_with(failed_suffix)) {
      const Json j = Json::parse(read_text(f), f);
      failed += "- " + j["id"].str() + ": " + j["failed"].str() + "\n";
      continue;
    }
    if (!f.ends_with(done)) continue;
    const std::string base = f.substr(0, f.size() - done.size());
    if (!fs::exists(base + ".baselines.json", ec)) continue;
    Json rec = Json::object();
    rec.set("case", Json::parse(read_text(base + ".case.json"), base + ".case.json"));
    rec.set("baselines", Json::parse(read_text(base + ".baselines.json"), base + ".baselines.json"));
    rec.set("default", Json::parse(read_text(f), f));
    const std::string bfile = base + "." + o.beside + ".json";
    if (!o.beside.empty() && fs::exists(bfile, ec)) rec.set("beside", Json::parse(read_text(bfile), bfile));
    records.push_back(rec);
  }
  if (records.empty() && failed.empty())
    bad_input("--summary " + o.summary + ": no case has both baselines and the variant '" + o.variant + "'");
  if (!records.empty()) std::printf("%s", quality::summary_markdown(records, o.variant, o.beside).c_str());
  if (!failed.empty()) std::printf("\nFailed (the run stopped at its numerics check; in no table above):\n%s", failed.c_str());
}

// The cases this part runs and the variant's options, everything checked before any work.
struct Selection {
  std::vector<quality::BenchCase> mine;
  int part = 1, parts = 1;
  pipeline::Options variant;  // the variant's method and options
  std::vector<float> grid_mu;  // --st-grid-mu
  std::string real_path;
  Video real;
};

Selection choose(const Opts& o) {
  Selection s;
  quality::CaseFilter filter;
  filter.classes = split_list(o.classes), filter.psfs = split_list(o.psfs);
  filter.photons = parse_photons("--photons", o.photons);
  if (std::sscanf(o.part.c_str(), "%d/%d", &s.part, &s.parts) != 2 || s.parts < 1 || s.part < 1 || s.part > s.parts)
    bad_input("--part " + o.part + ": expected K/N with 1 <= K <= N");
  if (o.variant.empty() || o.variant.find_first_of("/. ") != std::string::npos)
    bad_input("--variant '" + o.variant + "': a name without '/', '.' or spaces");
  if (o.variant == "default" && (!o.sets.empty() || o.method != "inr"))
    bad_input("--set and --method need --variant NAME: 'default' is stinr's defaults");
  s.variant.method = o.method;
  pipeline::check_options(s.variant);  // the method's name
  for (const std::string& x : o.sets) {
    const size_t eq = x.find('=');
    if (eq == std::string::npos || eq == 0) bad_input("--set " + x + ": expected OPTION=VALUE");
    if (o.method == "inr") pipeline::set_inr_option(s.variant.inr, x.substr(0, eq), x.substr(eq + 1));
    else pipeline::set_option_text(s.variant, x.substr(0, eq), x.substr(eq + 1));
  }
  pipeline::check_options(s.variant);
  for (const std::string& m : split_list(o.grid_mu)) {
    char* end = nullptr;
    const double v = std::strtod(m.c_str(), &end);
    if (end == m.c_str() || *end || !(v > 0) || v >= kTimeConstantMu)
      bad_input("--st-grid-mu " + m + ": a temporal weight must be a number in (0, " + num(kTimeConstantMu) + ")");
    s.grid_mu.push_back(float(v));
  }
  const std::vector<quality::BenchCase> cases = quality::select_cases(o.split, filter);
  for (size_t i = 0; i < cases.size(); ++i)
    if (int(i % size_t(s.parts)) == s.part - 1) s.mine.push_back(cases[i]);
  if (s.mine.empty()) bad_input("no case matches the selection (--classes, --photons, --psfs, --part)");
  s.real_path = real_psf_path(o.real_psf);
  s.real = load_real_psf(s.mine, s.real_path);
  return s;
}

// --export DIR: each case as `stinr simulate` writes one. Every case's folder is checked before
// any work; EXPORT itself is made when absent (and removed again if a case's folder is refused).
void export_cases(const Opts& o, const Selection& s) {
  const bool made = !fs::exists(fs::symlink_status(o.export_dir));
  if (made) {
    plan_output_folder(o.export_dir, {s.real_path}, false, "stinr bench scenes --export", "--export", "");
    fs::create_directories(o.export_dir);
  }
  std::vector<OutputFolder> outs;
  try {
    for (const quality::BenchCase& c : s.mine)
      outs.push_back(plan_output_folder(o.export_dir + "/" + c.id, {s.real_path}, false, "stinr bench scenes --export", "--export", ""));
  } catch (...) {
    std::error_code ec;
    if (made) fs::remove(o.export_dir, ec);
    throw;
  }
  OpenedBackend ob = open_backend({o.device});
  for (size_t k = 0; k < s.mine.size(); ++k) {
    const quality::CaseData d = quality::make_case(*ob.backend, s.mine[k], s.real);
    const OutputFolder& out = outs[k];
    const float pmax = max_value(d.psf);
    publish_folder(out, "{\"made_by\": \"stinr bench scenes --export\"}\n", [&](const std::string& tmp) {
      write_frames(tmp + "/gt", d.truth, 8, 1.f);
      write_motion(tmp + "/gt", d.truth_motion);
      write_frames(tmp + "/meas", d.meas, 16, 1.f / 65535.f);
      write_png(tmp + "/psf.png", d.psf, 0, 16, pmax > 0 ? 1.f / pmax : 1.f);
      write_text(tmp + "/case.json", quality::case_json(d).dump() + "\n");
    });
    std::printf("wrote %s\n", out.path.c_str());
  }
}

// --plan-only: the case and its plan, for the motion tests' evidence.
void plan_case(Backend& be, const quality::BenchCase& c, const Selection& s, const std::string& base) {
  const quality::CaseData d = quality::make_case(be, c, s.real);
  write_text(base + ".case.json", quality::case_json(d).dump() + "\n");
  const Plan p = make_plan(d.meas);
  write_text(base + ".plan.json", plan_json(p).dump() + "\n");
  std::printf("%-36s %-9s thirds %.3f (z %.1f) pair %.3f (z %.1f) photons %.1f\n", c.id.c_str(), p.solver.c_str(), p.noise.motion_ratio,
              p.noise.motion_z, p.noise.pair_ratio, p.noise.pair_z, p.noise.photons);
  std::fflush(stdout);
}

void print_case_row(const quality::BenchCase& c, const quality::DefaultRun& r, const Json& b) {
  // Without baselines (--no-baselines and none recorded) their columns read "-", never nan.
  char fb[32] = "             -", ab[32] = "             -", dfb[16] = "       -";
  if (!b.is_null()) {
    const double fp = b["fista"]["best"]["psnr"].number(), ap = b["fista_avg"]["best"]["psnr"].number();
    std::snprintf(fb, sizeof fb, "%6.2f / %.3f", fp, b["fista"]["best"]["ssim"].number());
    std::snprintf(ab, sizeof ab, "%6.2f / %.3f", ap, b["fista_avg"]["best"]["ssim"].number());
    std::snprintf(dfb, sizeof dfb, "%+8.2f", r.score.q.psnr - fp);
  }
  std::printf("%-36s %-9s %6.2f / %.3f %s %s %s %8.2f %8.1f\n", c.id.c_str(), r.score.solver.c_str(), r.score.q.psnr,
              r.score.q.ssim, fb, ab, dfb, r.score.q.psnr_moving, r.score.seconds);
  std::fflush(stdout);
}

// One case: its baselines unless recorded (or skipped), fista-st's grid when asked and not
// recorded, the variant unless recorded, its montage and row.
void run_case(Backend& be, const Opts& o, const Selection& s, const quality::BenchCase& c, const std::string& dir, bool have_b,
              bool need_variant, bool need_grid) {
  const std::string base = dir + "/cases/" + c.id;
  const std::string vfile = base + "." + o.variant + ".json", bfile = base + ".baselines.json";
  const std::string ffile = base + "." + o.variant + ".failed.json";
  const quality::CaseData d = quality::make_case(be, c, s.real);
  write_text(base + ".case.json", quality::case_json(d).dump() + "\n");
  if (need_grid) {
    const float centre = fista_tv_rule(measure_noise(d.meas).photons);
    const std::vector<float>& mu = s.grid_mu;
    const quality::Sweep g = mu.empty() ? quality::st_grid(be, d, centre, o.grid_split) : quality::st_lines(be, d, centre, mu);
    write_text(base + (mu.empty() ? ".st_grid.json" : ".st_grid_mu.json"), quality::sweep_json(g).dump() + "\n");
    const quality::MethodScore& b = g.runs[g.best];
    std::printf("%-36s st grid: %zu runs, best %.2f dB at tv %.3g tv_time %.3g %s\n", c.id.c_str(), g.runs.size(), b.q.psnr, b.tv,
                *b.tv_time, b.joint ? "joint" : "split");
    std::fflush(stdout);
  }
  Json b;
  Video fista_best, avg_best;
  if (have_b || !o.baselines) {
    if (have_b) b = Json::parse(read_text(bfile), bfile);
  } else {
    const quality::Sweep f = quality::tv_sweep(be, d, "fista"), a = quality::tv_sweep(be, d, "fista-avg");
    b = Json::object();
    b.set("fista", quality::sweep_json(f)).set("fista_avg", quality::sweep_json(a));
    write_text(bfile, b.dump() + "\n");
    fista_best = f.best_frames, avg_best = a.best_frames;
  }
  if (!need_variant) return;
  std::optional<quality::DefaultRun> run;
  try {
    run = quality::run_variant(be, d, s.variant);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Numerics) throw;
    // Recorded and reported by the summary as a miss; the other cases go on.
    write_text(ffile, Json::object().set("id", c.id).set("variant", o.variant).set("failed", e.what()).dump() + "\n");
    std::printf("%-36s failed: %s\n", c.id.c_str(), e.what());
    std::fflush(stdout);
    return;
  }
  const quality::DefaultRun& r = *run;
  write_text(vfile, quality::default_json(r).dump() + "\n");
  if (o.montages && !b.is_null()) {
    // The baselines' best frames again when they came from an earlier run (one run each).
    auto again = [&](const char* key, const char* method) {
      pipeline::Options po;
      po.method = method, po.history = false, po.fista.tv = float(b[key]["best"]["tv"].number());
      return pipeline::reconstruct(be, d.psf, d.meas, po).frames;
    };
    if (fista_best.data.empty()) fista_best = again("fista", "fista");
    if (avg_best.data.empty()) avg_best = again("fista_avg", "fista-avg");
    write_case_montage(dir + "/montages/" + c.id + "." + o.variant + ".png", d, fista_best, avg_best, r.result.frames);
  }
  print_case_row(c, r, b);
}

void run(const Opts& o) {
  if (o.out.empty() && o.export_dir.empty()) bad_input("give --out DIR (or --summary DIR, or --export DIR)");
  const Selection s = choose(o);
  if (!o.export_dir.empty()) return export_cases(o, s);
  const std::string dir = open_work_folder("--out", o.out, "stinr bench scenes", {s.real_path, config_file()});
  std::error_code ec;
  fs::create_directories(dir + "/cases", ec);
  if (o.montages) fs::create_directories(dir + "/montages", ec);
  OpenedBackend ob = open_backend({o.device});
  Backend& be = *ob.backend;
  std::printf("bench scenes: split %s, %zu case(s) (part %d/%d), variant %s, %s (%s, %d CPU threads)\n", o.split.c_str(), s.mine.size(),
              s.part, s.parts, o.variant.c_str(), be.kind_name().c_str(), be.device_name().c_str(), cpu_threads());
  std::printf("%-36s %-9s %14s %14s %14s %8s %8s %8s\n", "case", "solver", "default", "FISTA-TV best", "averaged best", "d FISTA",
              "moving", "seconds");
  std::fflush(stdout);
  for (const quality::BenchCase& c : s.mine) {
    const std::string base = dir + "/cases/" + c.id;
    // A variant that failed its numerics check on this case is recorded, not run again.
    const bool have_b = fs::exists(base + ".baselines.json", ec);
    const bool have_v = fs::exists(base + "." + o.variant + ".json", ec) || fs::exists(base + "." + o.variant + ".failed.json", ec);
    const bool need_grid = o.st_grid && !fs::exists(base + (o.grid_mu.empty() ? ".st_grid.json" : ".st_grid_mu.json"), ec);
    const bool need_v = !o.no_variant && !(have_v && (have_b || !o.baselines));
    const bool need_b = o.baselines && !have_b;
    if (o.plan_only) plan_case(be, c, s, base);
    else if (need_v || need_grid || need_b) run_case(be, o, s, c, dir, have_b, need_v, need_grid);
  }
}

}  // namespace

void add_bench_scenes(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("scenes", "The procedural scene benchmark: FISTA-TV at its best weight, averaged FISTA and the "
                                             "default INR on seeded scenes with a held-out test split (docs/quality.md)");
  auto o = std::make_shared<Opts>();
  add_options(cmd, *o);
  cmd->callback([o, &exit_code] {
    if (!o->summary.empty()) print_summary(*o);
    else run(*o);
    exit_code = 0;
  });
}

}  // namespace stinr::cli
