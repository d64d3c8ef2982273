// stinr bench kernels [--json] [--size N] [--repeats R] [--device D]
// Each kernel at the paper preset's shapes on one backend: the median device time (Vulkan
// timestamps; the CPU backend's own time of the op), GFLOP/s or GB/s, and the fraction of the
// same device's peak measured in the same run: fma_peak for arithmetic (FMA chains), axpby at
// 32 MiB per vector for memory bandwidth. A benchmark, never a test.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

#include "backend/select.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/fft_size.hpp"
#include "core/json.hpp"
#include "core/rng.hpp"
#include "inr/inr.hpp"
#include "options.hpp"

namespace stinr::cli {
namespace {

struct Row {
  std::string name, shape;
  double seconds = 0, flops = 0, bytes = 0;
  bool compute = true;  // measured against the FMA peak (else against bandwidth)
};

// A buffer of n floats uniform in [lo, hi) (seeded).
BufferPtr random_buffer(Backend& be, size_t n, uint64_t seed, float lo = -1.f, float hi = 1.f) {
  std::vector<float> v(n);
  Rng rng(seed);
  for (float& x : v) x = rng.uniform(lo, hi);
  BufferPtr b = be.alloc(n);
  be.upload(*b, v.data());
  return b;
}

// The median over `repeats` of the device time of one call of `run` (the sum of the backend's
// per-op times; the wall time when the backend reports none), after one warm-up call.
double median_seconds(Backend& be, int repeats, const std::function<void()>& run) {
  run();
  be.sync();
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    be.reset_timings();
    const auto t0 = std::chrono::steady_clock::now();
    run();
    be.sync();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double dev = 0;
    for (const auto& [name, tm] : be.timings()) dev += tm.total_ms / 1e3;
    t.push_back(dev > 0 ? dev : wall);
  }
  std::nth_element(t.begin(), t.begin() + long(t.size() / 2), t.end());
  return t[t.size() / 2];
}

// Each group of kernels appends its rows; n is the points of one frame.
void measure_peaks(Backend& be, int repeats, std::vector<Row>& rows) {
  {  // The arithmetic peak: 2^18 elements x 8 chains x 512 FMAs.
    const FmaPeakParams p{1u << 18, 512};
    auto x = random_buffer(be, p.n, 1), y = be.alloc(p.n);
    rows.push_back({"fma_peak", "2^18 x 8 chains x 512", median_seconds(be, repeats, [&] { be.fma_peak(p, *x, *y); }),
                    2.0 * p.n * kFmaChains * p.iters, 8.0 * p.n});
  }
  {  // The memory peak: y = a x + b y over 2^23 floats (two reads and a write).
    const AxpbyParams p{1u << 23, 0.5f, 0.5f};
    auto x = random_buffer(be, p.n, 2), y = random_buffer(be, p.n, 3);
    rows.push_back({"axpby", "2^23", median_seconds(be, repeats, [&] { be.axpby(p, *x, *y); }), 3.0 * p.n, 12.0 * p.n,
                    false});
  }
}

// One hidden layer of the paper's Object MLP, W x W, forward, backward to the data, to the weights.
void measure_mlp_layer(Backend& be, uint32_t n, int repeats, std::vector<Row>& rows) {
  const InrConfig paper = inr_preset("paper");
  const uint32_t W = uint32_t(paper.object_width);
  const MlpParams p{n, W, W, W, W, 1};
  auto in = random_buffer(be, size_t(n) * W, 4, 0.f, 1.f), w = random_buffer(be, p.weights(), 5, -0.1f, 0.1f);
  auto out = be.alloc(size_t(n) * W), din = be.alloc(size_t(n) * W), g = be.alloc(p.weights());
  const double f = 2.0 * n * W * W, bytes = 4.0 * (2.0 * n * W + double(p.weights()));
  const std::string shape = std::to_string(n) + " points, " + std::to_string(W) + " -> " + std::to_string(W);
  rows.push_back({"mlp_forward", shape, median_seconds(be, repeats, [&] { be.mlp_forward(p, *in, *w, *out); }), f, bytes});
  rows.push_back({"mlp_backward_data", shape,
                  median_seconds(be, repeats, [&] { be.mlp_backward_data(p, *out, *w, *in, *din); }), f, bytes});
  const MlpGradParams gp{n, W, W, W, W, 0};
  rows.push_back({"mlp_backward_weights", shape,
                  median_seconds(be, repeats, [&] { be.mlp_backward_weights(gp, *out, *in, *g); }),
                  2.0 * n * W * (W + 1.0), bytes});
}

// The whole Object MLP (paper: 8 x 256 on the encoded (x, y)), forward and back. Its activations
// may exceed a device's storage-buffer range (lavapipe's 128 MiB at 128x128): then on half the
// points, until they fit.
void measure_mlp_fused(Backend& be, uint32_t n, int repeats, std::vector<Row>& rows) {
  const InrConfig paper = inr_preset("paper");
  const uint32_t W = uint32_t(paper.object_width), D = uint32_t(paper.object_depth);
  const uint32_t in_dim = 2u * (1u + 2u * uint32_t(paper.enc_levels));
  MlpFusedParams p{n, in_dim, W, D, 1};
  BufferPtr acts;
  for (;;) {
    try {
      acts = be.alloc(p.acts());
      break;
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::OutOfResources || p.n < 2) throw;
      p.n /= 2;
    }
  }
  const std::string pts = std::to_string(p.n) + " points";
  auto in = random_buffer(be, size_t(p.n) * in_dim, 6), w = random_buffer(be, p.weights(), 7, -0.1f, 0.1f);
  auto deltas = random_buffer(be, p.acts(), 8), din = be.alloc(size_t(p.n) * in_dim);
  double f = 0;
  for (uint32_t l = 0; l <= D; ++l) f += 2.0 * p.n * p.layer_in(l) * p.layer_out(l);
  const double bytes = 4.0 * (double(p.acts()) + double(p.weights()) + double(p.n) * in_dim);
  const std::string shape = pts + ", " + std::to_string(in_dim) + " -> " + std::to_string(D) + " x " + std::to_string(W) + " -> 1";
  rows.push_back({"mlp_fused_forward", shape,
                  median_seconds(be, repeats, [&] { be.mlp_fused_forward(p, *in, *w, *acts); }), f, bytes});
  be.mlp_fused_forward(p, *in, *w, *acts);  // the activations the backward pass masks by
  rows.push_back({"mlp_fused_backward", shape,
                  median_seconds(be, repeats, [&] { be.mlp_fused_backward(p, *w, *acts, *deltas, *din); }), f, bytes});
}

void measure_encodings(Backend& be, uint32_t n, int repeats, std::vector<Row>& rows) {
  const std::string pts = std::to_string(n) + " points";
  {  // The spatial encoding of (x, y) at the paper's levels.
    const EncodeParams p{n, 2, uint32_t(inr_preset("paper").enc_levels), 0};
    auto in = random_buffer(be, size_t(n) * 2, 9), out = be.alloc(size_t(n) * p.width());
    rows.push_back({"encode", pts + ", 2 dims x " + std::to_string(p.levels) + " levels",
                    median_seconds(be, repeats, [&] { be.encode(p, *in, *out); }), 0, 4.0 * n * (2.0 + p.width()), false});
  }
  {  // The fast preset's object grid at a bright scene's finest level (64 cells; 8 levels x 2
    // features, tables of up to 2^16 entries): gathers of 4 corners a level, memory-bound.
    const GridConfig g = grid_to(64);
    const HashEncodeParams p = grid_params(g, n, 2);
    auto in = random_buffer(be, size_t(n) * 2, 12, -1.f, 1.f), table = random_buffer(be, p.params(), 13, -1e-2f, 1e-2f);
    auto out = be.alloc(size_t(n) * p.width()), acc = be.alloc(2 * p.params()), grad = be.alloc(p.params());
    auto din = be.alloc(size_t(n) * 2);
    const std::string shape = pts + ", " + std::to_string(p.levels) + " levels x " + std::to_string(p.features) + ", finest " +
                              std::to_string(g.finest());
    const double corners = 4.0 * n * p.levels * p.features;  // corner reads (or accumulator adds)
    const double bytes = 4.0 * (2.0 * n + double(n) * p.width()) + 4.0 * corners;
    rows.push_back({"hash_encode", shape, median_seconds(be, repeats, [&] { be.hash_encode(p, *in, *table, *out); }),
                    2 * corners, bytes, false});
    rows.push_back({"hash_encode_backward", shape, median_seconds(be, repeats, [&] { be.hash_encode_backward(p, *in, *out, *acc); }),
                    2 * corners, bytes + 4.0 * corners, false});
    rows.push_back({"hash_encode_backward_input", shape,
                    median_seconds(be, repeats, [&] { be.hash_encode_backward_input(p, *in, *table, *out, *din); }), 4 * corners,
                    bytes, false});
    const HashGradParams fp{uint32_t(p.params()), 0};
    rows.push_back({"hash_grad_finalize", std::to_string(fp.n) + " values",
                    median_seconds(be, repeats, [&] { be.hash_grad_finalize(fp, *acc, *grad); }), 0, 16.0 * fp.n, false});
  }
}

// The forward model's FFT pair on one frame's padded grid (S x S frames), and the spectrum product.
void measure_fft(Backend& be, int S, int repeats, std::vector<Row>& rows) {
  const int ny = fft_size(2 * S - 1), nx = fft_size(2 * S - 1);
  FftShape s{nx, ny, 1};
  auto plan = be.make_fft(s);
  const size_t floats = size_t(ny) * s.row_stride();
  auto data = random_buffer(be, floats, 10);
  const double N = double(nx) * ny;
  rows.push_back({"fft2 r2c + c2r", std::to_string(nx) + " x " + std::to_string(ny),
                  median_seconds(be, repeats, [&] { plan->forward(*data); plan->inverse(*data); }),
                  2 * 2.5 * N * std::log2(N), 2 * 2 * 4.0 * double(floats)});
  const CmulParams cp{1, 1, uint32_t(nx / 2 + 1), uint32_t(ny), 0};
  auto kernel = random_buffer(be, floats, 11);
  rows.push_back({"cmul", std::to_string(nx / 2 + 1) + " x " + std::to_string(ny) + " complex",
                  median_seconds(be, repeats, [&] { be.cmul(cp, *data, *kernel); }), 6.0 * cp.plane_complex(),
                  3 * 8.0 * double(cp.plane_complex()), false});
}

std::vector<Row> measure(Backend& be, int S, int repeats) {
  std::vector<Row> rows;
  const uint32_t n = uint32_t(S) * uint32_t(S);  // points of one frame
  measure_peaks(be, repeats, rows);
  measure_mlp_layer(be, n, repeats, rows);
  measure_mlp_fused(be, n, repeats, rows);
  measure_encodings(be, n, repeats, rows);
  measure_fft(be, S, repeats, rows);
  return rows;
}

}  // namespace

void add_bench_kernels(CLI::App& bench, int& exit_code) {
  auto* cmd = bench.add_subcommand("kernels", "Each kernel at the paper's shapes: time, GFLOP/s or GB/s, fraction of the measured peak");
  struct Opts {
    bool json = false;
    int size = 128, repeats = 5;
    std::string device;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_flag("--json", o->json, "Machine-readable output");
  cmd->add_option("--size", o->size, "Frame size N (N x N points)")->check(CLI::Range(16, 1024))->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "Timed calls per kernel (median reported)")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--device", o->device, "auto | cpu | vulkan | index | name (one backend per run)");
  cmd->callback([o, &exit_code] {
    OpenedBackend ob = open_backend({o->device});
    Backend& be = *ob.backend;
    const std::vector<Row> rows = measure(be, o->size, o->repeats);
    const double peak_gflops = rows[0].flops / rows[0].seconds / 1e9, peak_gbps = rows[1].bytes / rows[1].seconds / 1e9;
    Json j = Json::object(), ks = Json::array();
    j.set("backend", be.kind_name()).set("device", be.device_name()).set("peak_gflops", peak_gflops).set("peak_gbps", peak_gbps);
    if (!o->json)
      std::printf("kernels on %s (%s), median of %d; peak %.1f GFLOP/s (fma_peak), %.1f GB/s (axpby)\n%-22s %-40s %12s %10s %9s %8s\n",
                  be.kind_name().c_str(), be.device_name().c_str(), o->repeats, peak_gflops, peak_gbps, "kernel", "shape",
                  "ms", "GFLOP/s", "GB/s", "of peak");
    for (const Row& r : rows) {
      const double gflops = r.flops / r.seconds / 1e9, gbps = r.bytes / r.seconds / 1e9;
      const double frac = r.compute ? gflops / peak_gflops : gbps / peak_gbps;
      ks.push(Json::object()
                  .set("name", r.name).set("shape", r.shape).set("seconds", r.seconds)
                  .set("gflops", r.flops > 0 ? Json(gflops) : Json()).set("gbps", gbps).set("fraction_of_peak", frac)
                  .set("bound_by", r.compute ? "arithmetic" : "memory"));
      char gf[32] = "-";
      if (r.flops > 0) std::snprintf(gf, sizeof gf, "%.2f", gflops);
      if (!o->json)
        std::printf("%-22s %-40s %12.3f %10s %9.2f %7.1f%%\n", r.name.c_str(), r.shape.c_str(), 1e3 * r.seconds, gf, gbps,
                    100 * frac);
    }
    j.set("kernels", ks);
    if (o->json) std::printf("%s\n", j.dump().c_str());
    exit_code = 0;
  });
}

}  // namespace stinr::cli
