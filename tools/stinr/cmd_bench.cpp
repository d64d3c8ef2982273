// stinr bench conv [--json] [--repeats N] [--device D]
// Times one forward-model apply + adjoint per backend at a few sizes and prints medians,
// beside FFTW when it is installed. A benchmark, never a test: compare ratios from one run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "backend/cpu_backend.hpp"
#include "backend/select.hpp"
#include "bench_fftw.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/fft_size.hpp"
#include "core/json.hpp"
#include "core/threads.hpp"
#include "pipeline/method_step.hpp"
#include "recon/diffuser_model.hpp"
#include "inr/inr.hpp"
#include "inr/inr_flops.hpp"
#include "sim/scenes.hpp"
#include "sim/builtin.hpp"

namespace stinr::cli {
namespace {

double median_apply_adjoint(Backend& be, const Video& psf, int repeats, double* device_ms) {
  DiffuserModel A(be, psf, 1);
  const size_t n = psf.data.size();
  auto x = be.alloc(n), y = be.alloc(n);
  std::vector<float> ones(n, 0.5f);
  be.upload(*x, ones.data());
  A.apply(*x, *y);  // warm-up: lavapipe compiles shaders at the first dispatch
  A.adjoint(*y, *x);
  be.sync();
  be.reset_timings();
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    A.apply(*x, *y);
    A.adjoint(*y, *x);
    be.sync();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  double dev = 0;
  for (const auto& [name, tm] : be.timings()) dev += tm.total_ms;
  if (device_ms) *device_ms = dev / repeats;
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

template <class Step>
double median_of(int steps, Backend& be, Step&& step) {
  std::vector<double> t;
  for (int i = 0; i < steps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    step();
    be.sync();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

// Median seconds of one iteration of `method` on `frames` frames of hydra (pipeline::method_step:
// set-up and warm-up not timed).
double median_step(Backend& be, const std::string& method, const Video& psf, int frames, int steps) {
  const Shape& p = psf.shape;
  const Video truth = render_scene("hydra", frames, 1, p.height, p.width, 1);
  DiffuserModel A(be, psf, frames);
  auto x = be.alloc(truth.data.size()), y = be.alloc(truth.data.size());
  be.upload(*x, truth.data.data());
  A.apply(*x, *y);
  pipeline::MethodStep m = pipeline::method_step(be, method, psf, A, *y, frames, steps);
  for (int i = 0; i < m.warm_up; ++i) m.step();
  return median_of(std::min(steps, m.max_steps), be, m.step);
}

void add_bench_recon(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("recon", "Seconds per iteration of each reconstruction method on each backend");
  struct Opts {
    bool json = false;
    int steps = 10, frames = 8;
    std::string device, udn = "udn-small";
  };
  auto o = std::make_shared<Opts>();
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_option("--udn-preset", o->udn, "The untrained network's preset for its row (one Adam step on one frame)")
      ->check(CLI::IsMember({"udn-small", "udn-paper"}))
      ->capture_default_str();
  cmd->add_option("--steps", o->steps, "Timed iterations per case (median reported)")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--frames", o->frames, "Frames for the frame-by-frame method")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--device", o->device, "Vulkan device: auto (a GPU only) | vulkan (any, lavapipe too) | index | name");
  cmd->callback([o, &exit_code] {
    auto cpu = make_cpu_backend();
    OpenedBackend vk = open_backend({o->device.empty() ? "auto" : o->device});
    std::vector<Backend*> backends = {cpu.get()};
    if (vk.backend->kind() == BackendKind::Vulkan) backends.push_back(vk.backend.get());
    Json rows = Json::array();
    if (!o->json)
      std::printf("median of %d iterations, ms per iteration (fista, fista-st: 20 FGP iterations per prox; wiener: one solve; udn: one Adam step "
                  "on one frame, at most 3 timed; cpu: %d threads)\n"
                  "%-9s %-10s %-7s %6s %12s %12s\n", o->steps, cpu_threads(), "size", "method", "backend", "frames",
                  "ms/iter", "frames*it/s");
    for (int n : {128, 256}) {
      const Video psf = synthetic_psf(n, n, 1, 1);
      for (const std::string& method :
           {std::string("fista"), std::string("fista-avg"), std::string("fista-st"), std::string("admm"), std::string("wiener"), o->udn}) {
        const bool udn = method.rfind("udn", 0) == 0;
        const int frames = method == "fista-avg" || udn ? 1 : o->frames;  // averaged: one image per window; udn: per frame
        for (Backend* be : backends) {
          const double s = median_step(*be, method == "fista-avg" ? "fista" : method, psf, frames, o->steps);
          Json r = Json::object();
          r.set("size", std::to_string(n) + "x" + std::to_string(n)).set("method", method).set("backend", be->kind_name());
          r.set("frames", frames).set("seconds_per_iteration", s).set("frame_iterations_per_second", frames / s);
          rows.push(r);
          if (!o->json) {
            std::printf("%-9s %-10s %-7s %6d %12.2f %12.1f\n", (std::to_string(n) + "x" + std::to_string(n)).c_str(), method.c_str(),
                        be->kind_name().c_str(), frames, 1e3 * s, frames / s);
            std::fflush(stdout);
          }
        }
      }
    }
    if (o->json) {
      Json j = Json::object();
      j.set("benchmark", "recon").set("steps", o->steps).set("cpu_threads", cpu_threads());
      j.set("vulkan_device", backends.size() > 1 ? backends[1]->device_name() : "none").set("rows", rows);
      std::printf("%s\n", j.dump().c_str());
    }
    exit_code = 0;
  });
}


struct InrBenchOpts {
  bool json = false;
  int steps = 3, size = 128, frames_per_step = 2;
  std::string preset = "paper", device, backends = "cpu,vulkan", mlp = "both";
  bool ops = false;
};

// The backends named in --backends (a Vulkan one only where --device opens a Vulkan device).
struct BenchBackends {
  std::unique_ptr<Backend> cpu;
  OpenedBackend vk;
  std::vector<Backend*> list;
};

void open_bench_backends(const std::string& names, const std::string& device, BenchBackends& b) {
  if (names.find("cpu") != std::string::npos) {
    b.cpu = make_cpu_backend();
    b.list.push_back(b.cpu.get());
  }
  if (names.find("vulkan") != std::string::npos) {
    b.vk = open_backend({device.empty() ? "auto" : device});
    if (b.vk.backend->kind() == BackendKind::Vulkan) b.list.push_back(b.vk.backend.get());
  }
}

// One backend and MLP mode: the median step, each op's share; a row printed unless --json.
Json time_inr_step(Backend& be, InrConfig cfg, bool fused, const Video& psf, const Video& meas, const InrBenchOpts& o) {
  cfg.fused_mlp = fused;
  Inr inr(be, psf, meas, cfg);
  inr.step();  // warm-up (lavapipe compiles shaders at the first dispatch)
  be.sync();
  be.reset_timings();
  const double s = median_of(o.steps, be, [&] { inr.step(); });
  const char* mode = inr.fused() ? "fused" : fused ? "per-layer*" : "per-layer";
  Json r = Json::object();
  r.set("backend", be.kind_name()).set("device", be.device_name()).set("preset", o.preset).set("mlp", mode);
  r.set("size", o.size).set("frames_per_step", o.frames_per_step).set("parameters", double(inr.parameters()));
  r.set("seconds_per_step", s).set("frames_per_second", o.frames_per_step / s);
  // Each op's total over the timed steps, largest first.
  std::vector<std::pair<double, std::string>> ops;
  double total = 0;
  for (const auto& [name, t] : be.timings()) {
    ops.push_back({t.total_ms, name});
    total += t.total_ms;
  }
  std::sort(ops.rbegin(), ops.rend());
  Json jo = Json::object();
  for (const auto& [ms, name] : ops) jo.set(name, ms / o.steps / 1e3);
  r.set("op_seconds_per_step", jo);
  if (!o.json) {
    std::printf("%-8s %-10s %12zu %14.3f %12.2f\n", be.kind_name().c_str(), mode, inr.parameters(), s, o.frames_per_step / s);
    if (o.ops)
      for (const auto& [ms, name] : ops)
        if (total > 0 && ms > 0.01 * total) std::printf("    %-22s %5.1f%%\n", name.c_str(), 100 * ms / total);
    std::fflush(stdout);
  }
  return r;
}

void bench_inr(const InrBenchOpts& o) {
  InrConfig cfg = inr_preset(o.preset);
  cfg.frames_per_step = o.frames_per_step;
  cfg.iterations = o.steps + 1;
  const int N = o.size, F = std::max(4, o.frames_per_step);
  const Video psf = synthetic_psf(N, N, 1, 1);
  const Video meas = render_scene("hydra", F, 1, N, N, 1);
  BenchBackends backends;
  open_bench_backends(o.backends, o.device, backends);
  Json rows = Json::array();
  if (!o.json)
    std::printf("INR step, preset %s, %dx%d, %d frame(s) per step, median of %d steps (cpu: %d threads)\n%-8s %-10s %12s %14s %12s\n",
                o.preset.c_str(), N, N, o.frames_per_step, o.steps, cpu_threads(), "backend", "mlp", "parameters",
                "s / step", "frames / s");
  std::vector<bool> fused_modes;
  if (o.mlp != "per-layer") fused_modes.push_back(true);
  if (o.mlp != "fused") fused_modes.push_back(false);
  for (Backend* be : backends.list)
    for (bool fused : fused_modes) rows.push(time_inr_step(*be, cfg, fused, psf, meas, o));
  if (!o.json && o.mlp != "per-layer")
    std::printf("(per-layer*: fused asked for, but a layer is wider than %u or the outputs exceed the device's buffer range)\n",
                kMlpFusedMaxWidth);
  if (o.json) {
    Json j = Json::object();
    j.set("benchmark", "inr").set("cpu_threads", cpu_threads()).set("rows", rows);
    std::printf("%s\n", j.dump().c_str());
  }
}

// stinr bench inr: seconds per INR step (B frames through both MLPs, the forward model and
// back, and Adam) per backend, median of --steps timed steps after one warm-up step.
void add_bench_inr(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("inr", "Seconds per INR optimisation step on each backend");
  auto o = std::make_shared<InrBenchOpts>();
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_flag("--ops", o->ops, "Also print each op's share of a step (its time over the timed steps)");
  cmd->add_option("--preset", o->preset, "fast | paper | medium | small | tiny")->capture_default_str();
  cmd->add_option("--mlp", o->mlp, "MLP kernels: fused | per-layer | both")
      ->check(CLI::IsMember({"fused", "per-layer", "both"}))
      ->capture_default_str();
  cmd->add_option("--size", o->size, "Frame size N (N x N)")->check(CLI::Range(8, 512))->capture_default_str();
  cmd->add_option("--steps", o->steps, "Timed steps (median reported)")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--frames-per-step", o->frames_per_step, "Frames per step")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--backends", o->backends, "Comma-separated: cpu, vulkan")->capture_default_str();
  cmd->add_option("--device", o->device, "Vulkan device: auto (a GPU only) | vulkan (any, lavapipe too) | index | name");
  cmd->callback([o, &exit_code] {
    bench_inr(*o);
    exit_code = 0;
  });
}

// stinr bench step --preset P --size H W [--frames-per-step B] [--steps N] [--device D]
// [--precision fp32|fp16] [--json]: one INR step on one backend, with its FLOPs and op calls.
// FLOPs: 2 per multiply-add of both MLPs' layers, three times (forward, backward to the data,
// to the weights) per point of each of the step's frames, plus the forward model and its
// adjoint per frame (two FFT pairs at 2.5 N log2 N each and the spectrum products); the
// encodings, the warp and Adam are left out.
void add_bench_step(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("step", "One INR step on one backend: seconds, FLOPs and op calls (dispatches on Vulkan)");
  struct Opts {
    bool json = false;
    std::string preset = "paper", device, precision = "fp32";
    std::vector<int> size{128, 128};
    int steps = 3, frames_per_step = 2;
    bool frame_by_frame = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_option("--preset", o->preset, "fast | paper | medium | small | tiny")->capture_default_str();
  cmd->add_option("--size", o->size, "Frame size H W")->expected(2)->check(CLI::Range(8, 1024));
  cmd->add_option("--frames-per-step", o->frames_per_step, "Frames per step")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--steps", o->steps, "Timed steps (median reported)")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--device", o->device, "auto | cpu | vulkan | index | name");
  cmd->add_option("--precision", o->precision, "fp32 | fp16 (weights and hidden activations as halves)")->capture_default_str();
  cmd->add_flag("--frame-by-frame", o->frame_by_frame, "Each frame of a step on its own (the unbatched step, for comparison)");
  cmd->callback([o, &exit_code] {
    if (o->precision != "fp32" && o->precision != "fp16")
      bad_input("--precision '" + o->precision + "': expected fp32 or fp16");
    InrConfig cfg = inr_preset(o->preset);
    cfg.half_storage = o->precision == "fp16";
    cfg.frames_per_step = o->frames_per_step;
    cfg.iterations = o->steps + 1;
    cfg.batched_step = !o->frame_by_frame;
    const int H = o->size[0], W = o->size[1], F = std::max(4, o->frames_per_step);
    OpenedBackend ob = open_backend({o->device});
    Backend& be = *ob.backend;
    Inr inr(be, synthetic_psf(H, W, 1, 1), render_scene("hydra", F, 1, H, W, 1), cfg);
    inr.step();  // warm-up (lavapipe compiles shaders at the first dispatch)
    be.sync();
    be.reset_timings();
    const double s = median_of(o->steps, be, [&] { inr.step(); });
    long calls = 0;
    for (const auto& [name, t] : be.timings()) calls += t.count;
    const double flops = inr_step_flops(cfg, H, W, o->frames_per_step);  // the model's count (inr/inr_flops.hpp)
    Json j = Json::object();
    Json size = Json::array();
    size.push(H).push(W);
    j.set("preset", o->preset).set("backend", be.kind_name()).set("device", be.device_name()).set("size", size);
    j.set("frames_per_step", o->frames_per_step).set("seconds_per_step", s).set("flops_per_step", flops);
    j.set("dispatches_per_step", double(calls) / o->steps).set("precision", o->precision).set("batched", !o->frame_by_frame);
    if (o->json) {
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("INR step, preset %s, %dx%d, %d frame(s) per step, on %s (%s): %.4f s, %.3g FLOP (%.2f GFLOP/s), %.0f op calls\n",
                  o->preset.c_str(), H, W, o->frames_per_step, be.kind_name().c_str(), be.device_name().c_str(), s, flops,
                  flops / s / 1e9, double(calls) / o->steps);
    }
    exit_code = 0;
  });
}

}  // namespace

void add_bench(CLI::App& app, int& exit_code) {
  auto* bench = app.add_subcommand("bench", "Benchmarks (figures for docs/benchmarks.md)");
  bench->require_subcommand(1);
  add_bench_recon(*bench, exit_code);
  add_bench_inr(*bench, exit_code);
  add_bench_tradeoff(*bench, exit_code);
  add_bench_kernels(*bench, exit_code);
  add_bench_scenes(*bench, exit_code);
  add_bench_shards(*bench, exit_code);
  add_bench_step(*bench, exit_code);
  auto* conv = bench->add_subcommand("conv", "Forward model apply + adjoint on each backend, beside FFTW");
  struct Opts {
    bool json = false;
    int repeats = 9;
    std::string device;
  };
  auto o = std::make_shared<Opts>();
  conv->add_flag("--json", o->json, "Machine-readable output");
  conv->add_option("--repeats", o->repeats, "Timed runs per case (median reported)")->check(CLI::Range(1, 1000))->capture_default_str();
  conv->add_option("--device", o->device, "Vulkan device: auto (a GPU only) | vulkan (any, lavapipe too) | index | name");
  conv->callback([o, &exit_code] {
    auto cpu = make_cpu_backend();
    OpenedBackend vk = open_backend({o->device.empty() ? "auto" : o->device});
    Backend* gpu = vk.backend->kind() == BackendKind::Vulkan ? vk.backend.get() : nullptr;
    std::string why;
    auto fftw = FftwConv::open(&why);
    const int sizes[][2] = {{256, 256}, {512, 512}, {768, 1024}};
    Json rows = Json::array();
    if (!o->json) {
      std::printf("forward model apply + adjoint, median of %d runs, ms (cpu: %d threads; fftw: 1 thread%s)\n",
                  o->repeats, cpu_threads(), fftw ? "" : (", " + why).c_str());
      std::printf("%-10s %3s %-10s %10s %10s %12s %10s %9s %9s\n", "size HxW", "ch", "fft grid", "cpu", "vulkan",
                  "vulkan(dev)", "fftw", "cpu/fftw", "vk/fftw");
    }
    for (auto& hw : sizes)
      for (int ch : {1, 3}) {
        const Video psf = synthetic_psf(hw[0], hw[1], ch, 1);
        DiffuserModel probe(*cpu, psf, 1);
        const FftShape s = probe.fft_shape();
        double cpu_ms = median_apply_adjoint(*cpu, psf, o->repeats, nullptr), vk_dev = 0;
        const double vk_ms = gpu ? median_apply_adjoint(*gpu, psf, o->repeats, &vk_dev) : 0;
        const double fftw_ms = fftw ? fftw->median_ms(psf, s, o->repeats) : 0;
        Json r = Json::object();
        r.set("height", hw[0]).set("width", hw[1]).set("channels", ch);
        r.set("fft", std::to_string(s.ny) + "x" + std::to_string(s.nx));
        r.set("cpu_ms", cpu_ms).set("cpu_threads", cpu_threads());
        if (gpu) r.set("vulkan_ms", vk_ms).set("vulkan_device_ms", vk_dev);
        if (fftw) r.set("fftw_ms", fftw_ms).set("cpu_over_fftw", cpu_ms / fftw_ms);
        if (fftw && gpu) r.set("vulkan_over_fftw", vk_ms / fftw_ms);
        rows.push(r);
        if (!o->json) {
          auto num = [](bool have, double v) { char b[32]; std::snprintf(b, sizeof b, have ? "%.2f" : "-", v); return std::string(b); };
          std::printf("%-10s %3d %-10s %10s %10s %12s %10s %9s %9s\n",
                      (std::to_string(hw[0]) + "x" + std::to_string(hw[1])).c_str(), ch,
                      (std::to_string(s.ny) + "x" + std::to_string(s.nx)).c_str(), num(true, cpu_ms).c_str(),
                      num(gpu, vk_ms).c_str(), num(gpu, vk_dev).c_str(), num(bool(fftw), fftw_ms).c_str(),
                      num(bool(fftw), cpu_ms / fftw_ms).c_str(), num(fftw && gpu, vk_ms / fftw_ms).c_str());
          std::fflush(stdout);
        }
      }
    if (o->json) {
      Json j = Json::object();
      j.set("benchmark", "conv").set("repeats", o->repeats).set("cpu_threads", cpu_threads());
      j.set("vulkan_device", gpu ? gpu->device_name() : "none");
      j.set("fftw", fftw ? "libfftw3f.so.3" : why);
      j.set("rows", rows);
      std::printf("%s\n", j.dump().c_str());
    }
    exit_code = 0;
  });
}

}  // namespace stinr::cli
