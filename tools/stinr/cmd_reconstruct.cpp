// stinr reconstruct --psf FILE --meas DIR|FILE --method fista|fista-avg --out DIR [--iters N]
//   [--tv W] [--window W] [--device D] [--downsample K] [--bg B] [--gt DIR] [--metrics-json FILE]
// The driver: it loads and normalises the data, runs an algorithm object, reports progress and
// writes the frames (16-bit, one scale for the whole video) and the metrics.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "backend/select.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/json.hpp"
#include "core/metrics.hpp"
#include "io/dataset.hpp"
#include "io/image_io.hpp"
#include "progress.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/fista.hpp"

namespace stinr::cli {
namespace {

Video frames_of(const Video& v, int first, int count) {
  Video out(Shape{count, v.shape.channels, v.shape.height, v.shape.width});
  std::copy(v.plane(first, 0), v.plane(first, 0) + out.data.size(), out.data.begin());
  return out;
}

}  // namespace

void add_reconstruct(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("reconstruct", "Reconstruct frames from DiffuserCam measurements");
  struct Opts {
    std::string psf, meas, method, out, device, bg = "none", gt, metrics;
    int iters = 200, window = 0, downsample = 1;
    float tv = 3e-4f;  // measured on hydra: best compromise at 50 and 1000 photons (docs/baselines.md)
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--psf", o->psf, "PSF image (any normalisation)")->required();
  cmd->add_option("--meas", o->meas, "Measurements: a folder of frames sorted by name, or one file")->required();
  cmd->add_option("--method", o->method, "fista (frame by frame, TV) | fista-avg (measurements averaged over --window)")
      ->required();
  cmd->add_option("--out", o->out, "Output folder for frame_000.png ...")->required();
  cmd->add_option("--iters", o->iters, "Iterations")->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--tv", o->tv,
                  "TV weight mu in 1/2||Ax - y||^2 + mu TV(x), with the PSF summing to 1 and the measurements scaled "
                  "to a maximum of 1")->capture_default_str();
  cmd->add_option("--window", o->window, "fista-avg: frames averaged together (0 = all); fista: frames per batch");
  cmd->add_option("--device", o->device, "auto | cpu | vulkan | index | name");
  cmd->add_option("--downsample", o->downsample, "Box-downsample PSF and measurements by 2^k")->capture_default_str();
  cmd->add_option("--bg", o->bg, "Background: none | corner | VALUE")->capture_default_str();
  cmd->add_option("--gt", o->gt, "Ground-truth frames: adds psnr_mean and ssim_mean to the metrics");
  cmd->add_option("--metrics-json", o->metrics, "Write the metrics here");
  cmd->callback([o, &exit_code] {
    // Check every option before reading or writing anything.
    if (o->method == "admm" || o->method == "wiener" || o->method == "inr")
      bad_input("--method " + o->method + " is not implemented yet; available: fista, fista-avg");
    if (o->method != "fista" && o->method != "fista-avg")
      bad_input("--method '" + o->method + "': expected fista or fista-avg");
    if (!(o->tv >= 0) || !std::isfinite(o->tv)) bad_input("--tv must be a finite number >= 0");
    if (o->window < 0) bad_input("--window must be >= 0");
    const Background bg = parse_background(o->bg);
    DataPair d = load_pair(o->psf, o->meas, {bg, o->downsample});
    Video gt;
    if (!o->gt.empty()) {
      gt = to_unit(read_frames(o->gt));
      if (!(gt.shape == d.meas.shape))
        bad_input("--gt " + o->gt + " is " + gt.shape.str() + " but the measurements are " + d.meas.shape.str());
    }
    // One scale for the whole video: measurements to a maximum of 1.
    const float ymax = max_value(d.meas);
    if (!(ymax > 0)) bad_input(o->meas + ": the measurements are all zero (after background subtraction?)");
    for (float& v : d.meas.data) v /= ymax;

    OpenedBackend ob = open_backend({o->device});
    Backend& be = *ob.backend;
    const Shape& s = d.meas.shape;
    const int F = s.frames;
    const bool avg = o->method == "fista-avg";
    const int window = o->window > 0 ? std::min(o->window, F) : F;
    Video rec(s);
    double residual = 0;
    const auto t0 = std::chrono::steady_clock::now();
    int batches = 0;
    for (int f0 = 0; f0 < F; f0 += window, ++batches) {
      const int n = std::min(window, F - f0);
      Video y = frames_of(d.meas, f0, n);
      if (avg) {  // the mean of the window's measurements, reconstructed once
        Video mean(Shape{1, s.channels, s.height, s.width});
        for (int f = 0; f < n; ++f)
          for (size_t i = 0; i < mean.data.size(); ++i) mean.data[i] += y.plane(f, 0)[i] / float(n);
        y = std::move(mean);
      }
      DiffuserModel A(be, d.psf, y.shape.frames);
      auto yb = be.alloc(y.data.size());
      be.upload(*yb, y.data.data());
      FistaConfig cfg;
      cfg.weight = o->tv;
      cfg.iterations = o->iters;
      Fista alg(A, *yb, cfg);
      Progress progress(o->method + " frames " + std::to_string(f0) + "-" + std::to_string(f0 + n - 1), o->iters,
                        std::max(1, o->iters / 10));
      const int loss_every = std::max(1, o->iters / 20);
      while (!alg.done()) {
        alg.step();
        const int it = alg.iteration();
        progress.update(it, it % loss_every == 0 || alg.done() ? alg.data_residual() : -1);
      }
      progress.finish();
      residual += alg.data_residual();
      std::vector<float> x(y.data.size());
      be.download(alg.x(), x.data());
      for (int f = 0; f < n; ++f) {
        const float* src = x.data() + (avg ? 0 : size_t(f) * s.channels * s.plane());
        std::copy(src, src + size_t(s.channels) * s.plane(), rec.plane(f0 + f, 0));
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    float xmax = 0;
    for (float v : rec.data) {
      if (!std::isfinite(v)) throw Error(ErrorKind::DeviceFailure, "the reconstruction diverged (non-finite values)");
      xmax = std::max(xmax, v);
    }
    const float out_scale = xmax > 0 ? 1.f / xmax : 1.f;

    Json m = Json::object();
    m.set("method", o->method).set("backend", be.kind_name()).set("device", be.device_name());
    m.set("iterations", o->iters).set("tv", double(o->tv)).set("window", window).set("frames", F);
    m.set("seconds_total", seconds).set("seconds_per_iteration", seconds / (double(o->iters) * batches));
    m.set("output_scale", double(out_scale)).set("measurement_scale", 1.0 / ymax).set("data_residual", residual);
    char quality[96] = "";
    if (!gt.data.empty()) {
      const VideoMetrics vm = evaluate(gt, rec, true);
      m.set("psnr_mean", vm.psnr_mean).set("ssim_mean", vm.ssim_mean).set("eval_scale", vm.scale);
      m.set("psnr_static", vm.static_region.psnr).set("psnr_moving", vm.moving_region.psnr);
      std::snprintf(quality, sizeof quality, ", PSNR %.2f dB, SSIM %.4f", vm.psnr_mean, vm.ssim_mean);
    }
    publish_folder(o->out, [&](const std::string& tmp) { write_frames(tmp, rec, 16, out_scale); });
    if (!o->metrics.empty()) write_text(o->metrics, m.dump() + "\n");
    std::printf("reconstruct: %s, %d frame(s), %.2f s (%.2f ms per iteration)%s; wrote %s/\n", o->method.c_str(), F,
                seconds, 1e3 * seconds / (double(o->iters) * batches), quality, o->out.c_str());
    exit_code = 0;
  });
}

}  // namespace stinr::cli
