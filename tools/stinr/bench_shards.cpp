// stinr bench shards: one INR run over a simulated video against the same run as N shards on
// this machine's cores (N processes of one thread at once, then stinr merge), medians of
// --repeats, with the merged frames compared to the one process's by their bytes. The figures
// of docs/scale.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/json.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "io/subprocess.hpp"
#include "options.hpp"

namespace stinr::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct ShardBench {
  std::string out, scene = "hydra", preset = "tiny";
  int frames = 48, height = 48, width = 48, window = 8, iters = 1000, shards = 2, repeats = 3, threads = 0;
  double photons = 20;
  bool slurm = false;  // the shards as a Slurm job array (stinr slurm submit) on the cluster SLURM_CONF names
};

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Runs stinr with STINR_THREADS=threads; its seconds. BadInput with its message when it fails.
double run_stinr(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {fs::read_symlink("/proc/self/exe").string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto t = Clock::now();
  const io::ProgramOutput r = io::run_program(argv, size_t(1) << 20);
  const double s = since(t);
  if (r.exit_code != 0) {
    const size_t at = r.err.rfind("stinr: ");  // its last message
    bad_input("bench shards: stinr " + args[0] + " failed: " + r.err.substr(at == std::string::npos ? 0 : at));
  }
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// --slurm: stinr slurm submit into DIR/slurm (a rerun's earlier one, the bench's own, removed
// first), timed from the submission to the merged output.
double slurm_shards(const ShardBench& o, const std::string& dir, const std::vector<std::string>& rec) {
  const std::string out = dir + "/slurm";
  std::error_code ec;
  fs::remove_all(out, ec), fs::remove_all(out + ".slurm", ec);
  std::vector<std::string> a = {"slurm", "submit", "--shards", std::to_string(o.shards), "--cpus-per-shard", "1", "--out", out};
  for (const std::string& x : rec)
    if (x != "reconstruct" && x != "--force") a.push_back(x);
  const auto t = Clock::now();
  run_stinr(a);
  while (!fs::exists(out + "/run.json")) {
    if (since(t) > 3600) bad_input("bench shards --slurm: no merged output after an hour (stinr slurm status " + out + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return since(t);
}

bool same_bytes(const std::string& a, const std::string& b) { return read_text(a, size_t(1) << 30) == read_text(b, size_t(1) << 30); }

void bench_shards(const ShardBench& o) {
  if (o.shards < 1 || o.repeats < 1) bad_input("bench shards: --shards and --repeats must be at least 1");
  const std::string dir = open_work_folder("--out", o.out, "stinr bench shards", {});
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int wide = o.threads > 0 ? o.threads : cores;
  const std::string sim = dir + "/sim";
  if (!fs::exists(sim + "/meas"))
    run_stinr({"simulate", "--scene", o.scene, "--frames", std::to_string(o.frames), "--size", std::to_string(o.height),
               std::to_string(o.width), "--photons", std::to_string(o.photons), "--seed", "1", "--out", sim, "--force"});
  const std::vector<std::string> rec = {"reconstruct", "--psf", sim + "/psf.png", "--meas", sim + "/meas", "--method", "inr",
                                        "--preset", o.preset, "--iters", std::to_string(o.iters), "--window", std::to_string(o.window),
                                        "--device", "cpu", "--save", "npy", "--force"};
  auto with = [&](std::vector<std::string> a, std::initializer_list<std::string> more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  std::vector<double> one1, onew, sharded, merged;
  bool same = true;
  for (int rep = 0; rep < o.repeats; ++rep) {
    setenv("STINR_THREADS", "1", 1);
    one1.push_back(run_stinr(with(rec, {"--out", dir + "/one_1"})));
    setenv("STINR_THREADS", std::to_string(wide).c_str(), 1);
    onew.push_back(run_stinr(with(rec, {"--out", dir + "/one_n"})));
    if (o.slurm) {  // submit to merged, on the cluster
      const double s = slurm_shards(o, dir, rec);
      sharded.push_back(s), merged.push_back(0);
      same = same && same_bytes(dir + "/one_1/recon.npy", dir + "/slurm/recon.npy") &&
             same_bytes(dir + "/one_1/trajectories.csv", dir + "/slurm/trajectories.csv");
      std::printf("bench shards: repeat %d: one process %.2f s (1 thread), %.2f s (%d threads); %d Slurm tasks, submit to merged %.2f s\n",
                  rep + 1, one1.back(), onew.back(), wide, o.shards, s);
      continue;
    }
    // The shards at once, one thread each.
    setenv("STINR_THREADS", "1", 1);
    const auto t = Clock::now();
    std::vector<std::thread> workers;
    std::vector<std::string> errors(size_t(o.shards));
    for (int k = 0; k < o.shards; ++k)
      workers.emplace_back([&, k] {
        try {
          run_stinr(with(rec, {"--shard", std::to_string(k) + "/" + std::to_string(o.shards), "--out",
                               dir + "/shard_" + std::to_string(k)}));
        } catch (const Error& e) {
          errors[size_t(k)] = e.what();
        }
      });
    for (auto& w : workers) w.join();
    for (const auto& e : errors)
      if (!e.empty()) bad_input(e);
    const double shards_s = since(t);
    setenv("STINR_THREADS", std::to_string(wide).c_str(), 1);  // the merge: one process, every core
    std::vector<std::string> m = {"merge", dir + "/merged", "--force"};
    for (int k = 0; k < o.shards; ++k) m.push_back(dir + "/shard_" + std::to_string(k));
    const double merge_s = run_stinr(m);
    sharded.push_back(shards_s + merge_s), merged.push_back(merge_s);
    same = same && same_bytes(dir + "/one_1/recon.npy", dir + "/merged/recon.npy") &&
           same_bytes(dir + "/one_1/trajectories.csv", dir + "/merged/trajectories.csv");
    std::printf("bench shards: repeat %d: one process %.2f s (1 thread), %.2f s (%d threads); %d shards %.2f s + merge %.2f s\n",
                rep + 1, one1.back(), onew.back(), wide, o.shards, shards_s, merge_s);
  }
  const double a = median(one1), b = median(onew), c = median(sharded), d = median(merged);
  Json j = Json::object();
  j.set("scene", o.scene).set("frames", o.frames).set("height", o.height).set("width", o.width).set("window", o.window);
  j.set("preset", o.preset).set("iters", o.iters).set("shards", o.shards).set("repeats", o.repeats).set("cores", cores);
  j.set("one_process_1_thread_s", a).set("one_process_threads", wide).set("one_process_n_threads_s", b);
  j.set("shards_with_merge_s", c).set("merge_s", d).set("speedup_vs_1_thread", a / c).set("speedup_vs_threads", b / c);
  j.set("merged_bits_equal_one_process", same).set("slurm", o.slurm);
  write_text(dir + "/shards.json", j.dump() + "\n");
  std::printf("bench shards: %s, %d frames of %dx%d, windows of %d, preset %s, %d iterations, %d core(s), medians of %d:\n"
              "  one process: %.2f s on 1 thread, %.2f s on %d\n  %d shards of 1 thread%s: %.2f s%s\n"
              "  speedup %.2fx against one thread, %.2fx against %d threads; merged recon.npy and tracks %s the one process's\n",
              o.scene.c_str(), o.frames, o.height, o.width, o.window, o.preset.c_str(), o.iters, cores, o.repeats, a, b, wide,
              o.shards, o.slurm ? " as Slurm tasks, submit to merged" : " at once + merge", c,
              o.slurm ? "" : (" (merge " + std::to_string(d).substr(0, 4) + " s)").c_str(), a / c, b / c, wide,
              same ? "identical to" : "DIFFERENT from");
  if (!same) throw Error(ErrorKind::Numerics, "bench shards: the merged output differs from the one process's");
}

}  // namespace

void add_bench_shards(CLI::App& bench, int& exit_code) {
  auto o = std::make_shared<ShardBench>();
  auto* cmd = bench.add_subcommand("shards", "One INR run against the same run as N shards at once on this machine, then merged");
  cmd->add_option("--out", o->out, "Work folder (its files are replaced on a rerun)")->required();
  cmd->add_option("--shards", o->shards, "Shards run at once, one thread each")->capture_default_str();
  cmd->add_option("--threads", o->threads, "The one process's threads (default: every core)");
  cmd->add_option("--scene", o->scene, "Built-in scene")->capture_default_str();
  cmd->add_option("--frames", o->frames, "Frames")->capture_default_str();
  cmd->add_option("--size", o->height, "Height = width")->capture_default_str();
  cmd->add_option("--window", o->window, "INR window")->capture_default_str();
  cmd->add_option("--preset", o->preset, "INR preset")->capture_default_str();
  cmd->add_option("--iters", o->iters, "Steps per window")->capture_default_str();
  cmd->add_option("--photons", o->photons, "Photons")->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "Timed repeats (medians reported)")->capture_default_str();
  cmd->add_flag("--slurm", o->slurm, "Run the shards as a Slurm job array (stinr slurm submit) on the cluster of SLURM_CONF, "
                                     "timed from the submission to the merged output");
  cmd->callback([o, &exit_code] {
    o->width = o->height;
    bench_shards(*o);
    exit_code = 0;
  });
}

}  // namespace stinr::cli
