// stinr reconstruct --psf FILE --meas DIR|FILE --method fista|fista-avg|admm|wiener --out DIR
//   [--iters N] [--tv W] [--window W] [--mu1 --mu2 --mu3] [--lambda L] [--device D]
//   [--downsample K] [--bg B] [--gt DIR] [--metrics-json FILE]
// The driver: it loads and normalises the data, runs the method (baselines.hpp), and writes
// the frames (16-bit, one scale for the whole video) and the metrics.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "backend/select.hpp"
#include "baselines.hpp"
#include "inr_run.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json.hpp"
#include "core/metrics.hpp"
#include "io/dataset.hpp"
#include "io/image_io.hpp"

namespace stinr::cli {

void add_reconstruct(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("reconstruct", "Reconstruct frames from DiffuserCam measurements");
  struct Opts {
    std::string psf, meas, method, out, device, bg = "none", gt, metrics;
    int iters = 200, window = 0, downsample = 1;
    float tv = -1, lambda = -1;
    float mu1 = 1e-6f, mu2 = 1e-5f, mu3 = 4e-5f;
    std::string preset = "paper";
    int frames_per_step = -1, enc_max_freq = -1;
    uint64_t seed = 1;
    float lr_object = -1, lr_motion = -1, lr_decay = -1, ema = -1;
    int t_levels = -1, motion_xy_levels = -1;
    float coarse_to_fine = -1;
    std::string output;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--psf", o->psf, "PSF image (any normalisation)")->required();
  cmd->add_option("--meas", o->meas, "Measurements: a folder of frames sorted by name, or one file")->required();
  cmd->add_option("--method", o->method,
                  "fista (frame by frame, TV) | fista-avg (measurements averaged over --window) | admm (Antipa et al. "
                  "2018, TV) | wiener (closed form) | inr (the space-time INR)")
      ->required();
  cmd->add_option("--out", o->out, "Output folder for frame_000.png ...")->required();
  CLI::Option* iters_opt = cmd->add_option("--iters", o->iters, "Iterations (fista, fista-avg, admm; inr: steps, default the preset's)")
      ->check(CLI::Range(1, 1000000))->capture_default_str();
  cmd->add_option("--preset", o->preset, "inr: paper (Motion 2x64, Object 8x256) | medium (2x64, 4x128) | small (2x32, 4x64) | tiny (2x16, 2x32)")
      ->capture_default_str();
  cmd->add_option("--frames-per-step", o->frames_per_step, "inr: frames per optimisation step (default the preset's)");
  cmd->add_option("--enc-max-freq", o->enc_max_freq,
                  "inr: the spatial encoding's highest frequency, in cycles across the image (a power of 2)");
  cmd->add_option("--lr-object", o->lr_object, "inr: Adam learning rate of the Object MLP (default the preset's)");
  cmd->add_option("--lr-motion", o->lr_motion, "inr: Adam learning rate of the Motion MLP (default the preset's)");
  cmd->add_option("--output", o->output, "inr: output activation sigmoid | relu | squareplus (default the preset's)");
  cmd->add_option("--coarse-to-fine", o->coarse_to_fine,
                  "inr: fraction of the steps over which the spatial encoding's levels switch on (0 = off)");
  cmd->add_option("--lr-decay", o->lr_decay, "inr: factor the learning rates reach by the last step (default the preset's)");
  cmd->add_option("--ema", o->ema, "inr: render with a moving average of the parameters of this decay, 0 = off (default the preset's)");
  cmd->add_option("--t-levels", o->t_levels, "inr: levels of the time encoding (default the preset's)");
  cmd->add_option("--motion-xy-levels", o->motion_xy_levels,
                  "inr: levels of the Motion MLP's (x, y) encoding, 0 = raw (x, y) (default the preset's)");
  cmd->add_option("--seed", o->seed, "inr: seed of the initialisation and of the frame order")->capture_default_str();
  CLI::Option* tv_opt = cmd->add_option("--tv", o->tv,
                  "TV weight. fista: mu in 1/2||Ax - y||^2 + mu TV(x), the PSF summing to 1 and the measurements scaled "
                  "to a maximum of 1 (default " + num(kDefaultTvFista) + "); admm: the tutorial's tau, the PSF and each "
                  "frame of unit L2 norm (default " + num(kDefaultTvAdmm) + ")");
  cmd->add_option("--mu1", o->mu1, "admm: penalty of v = Mx")->capture_default_str();
  cmd->add_option("--mu2", o->mu2, "admm: penalty of u = Psi x")->capture_default_str();
  cmd->add_option("--mu3", o->mu3, "admm: penalty of w = x (non-negativity)")->capture_default_str();
  CLI::Option* lambda_opt = cmd->add_option("--lambda", o->lambda,
                  "wiener: lambda in 1/2||Mx - y||^2 + lambda/2||x||^2, the PSF of unit L2 norm (default " +
                      num(kDefaultWienerLambda) + ")");
  cmd->add_option("--window", o->window, "fista-avg: frames averaged together (0 = all); other methods: frames per batch");
  cmd->add_option("--device", o->device, "auto | cpu | vulkan | index | name");
  cmd->add_option("--downsample", o->downsample, "Box-downsample PSF and measurements by 2^k")->capture_default_str();
  cmd->add_option("--bg", o->bg, "Background: none | corner | VALUE")->capture_default_str();
  cmd->add_option("--gt", o->gt, "Ground-truth frames: adds psnr_mean and ssim_mean to the metrics");
  cmd->add_option("--metrics-json", o->metrics, "Write the metrics here");
  cmd->callback([o, tv_opt, lambda_opt, iters_opt, &exit_code] {
    // Check every option before reading or writing anything.
    const bool inr = o->method == "inr";
    if (!inr && !is_baseline(o->method))
      bad_input("--method '" + o->method + "': expected fista, fista-avg, admm, wiener or inr");
    if (inr) inr_preset(o->preset);  // a bad name fails here, before anything is read
    // Not given: the method's default (baselines.hpp).
    const bool tv_given = tv_opt->count() > 0, lambda_given = lambda_opt->count() > 0;
    if (tv_given && (!(o->tv >= 0) || !std::isfinite(o->tv))) bad_input("--tv must be a finite number >= 0, got " + num(o->tv));
    if (lambda_given && (!(o->lambda > 0) || !std::isfinite(o->lambda)))
      bad_input("--lambda must be a finite number > 0, got " + num(o->lambda));
    for (auto [name, v] : {std::pair{"--mu1", o->mu1}, {"--mu2", o->mu2}, {"--mu3", o->mu3}})
      if (!(v > 0) || !std::isfinite(v)) bad_input(std::string(name) + " must be a finite number > 0, got " + num(v));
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
    BaselineResult r;
    InrResult ir;
    if (inr) {
      InrSpec spec;
      spec.preset = o->preset;
      spec.iters = iters_opt->count() > 0 ? o->iters : -1;
      spec.frames_per_step = o->frames_per_step;
      spec.window = o->window;
      spec.enc_max_freq = o->enc_max_freq;
      spec.seed = o->seed;
      spec.lr_object = o->lr_object;
      spec.lr_motion = o->lr_motion;
      spec.lr_decay = o->lr_decay;
      spec.ema = o->ema;
      spec.t_levels = o->t_levels;
      spec.motion_xy_levels = o->motion_xy_levels;
      spec.output = o->output;
      spec.coarse_to_fine = o->coarse_to_fine;
      ir = run_inr(be, d.psf, d.meas, spec);
      r.rec = ir.rec;
      r.seconds = ir.seconds;
      r.iterations = ir.steps / std::max(1, ir.windows);
      r.batches = ir.windows;
      r.residual = ir.residual;
    } else {
      BaselineSpec spec;
      spec.method = o->method;
      spec.iters = o->iters;
      spec.tv = tv_given ? o->tv : -1;
      spec.lambda = lambda_given ? o->lambda : -1;
      spec.mu1 = o->mu1, spec.mu2 = o->mu2, spec.mu3 = o->mu3;
      spec.window = o->window;
      r = run_baseline(be, d.psf, d.meas, spec);
    }
    // Negative values (ADMM's x before it meets its non-negative split, Wiener's ringing) are
    // clipped at 0 when written; the scale maps the largest value to full scale.
    float xmax = 0;
    for (float v : r.rec.data) {
      if (!std::isfinite(v)) throw Error(ErrorKind::DeviceFailure, "the reconstruction diverged (non-finite values)");
      xmax = std::max(xmax, v);
    }
    const float out_scale = xmax > 0 ? 1.f / xmax : 1.f;
    const double per_it = r.seconds / (double(r.iterations) * r.batches);

    Json m = Json::object();
    m.set("method", o->method).set("backend", be.kind_name()).set("device", be.device_name());
    m.set("iterations", r.iterations).set("window", o->window > 0 ? std::min(o->window, d.meas.shape.frames) : d.meas.shape.frames);
    m.set("frames", d.meas.shape.frames);
    if (o->method == "wiener") m.set("lambda", double(r.lambda));
    else if (!inr) m.set("tv", double(r.tv));
    if (inr) {
      const InrConfig& c = ir.config;
      m.set("preset", o->preset).set("parameters", double(ir.parameters)).set("seconds_per_step", ir.seconds_per_step);
      m.set("frames_per_step", c.frames_per_step).set("enc_levels", c.enc_levels).set("enc_max_freq", 1 << std::max(0, c.enc_levels - 1));
      m.set("t_levels", c.t_levels).set("lr_object", double(c.lr_object)).set("lr_motion", double(c.lr_motion));
      m.set("lr_decay", double(c.lr_decay)).set("ema", double(c.ema)).set("motion_xy_levels", c.motion_xy_levels);
      m.set("inr_output_scale", double(c.output_scale)).set("seed", double(o->seed)).set("loss", ir.final_loss);
    }
    if (o->method == "admm") m.set("mu1", double(o->mu1)).set("mu2", double(o->mu2)).set("mu3", double(o->mu3));
    m.set("seconds_total", r.seconds).set("seconds_per_iteration", per_it);
    m.set("output_scale", double(out_scale)).set("measurement_scale", 1.0 / ymax).set("data_residual", r.residual);
    char quality[96] = "";
    if (!gt.data.empty()) {
      Video clipped = r.rec;
      for (auto& v : clipped.data) v = std::max(v, 0.f);
      const VideoMetrics vm = evaluate(gt, clipped, true);
      m.set("psnr_mean", vm.psnr_mean).set("ssim_mean", vm.ssim_mean).set("eval_scale", vm.scale);
      m.set("psnr_static", vm.static_region.psnr).set("psnr_moving", vm.moving_region.psnr);
      std::snprintf(quality, sizeof quality, ", PSNR %.2f dB, SSIM %.4f", vm.psnr_mean, vm.ssim_mean);
    }
    publish_folder(o->out, [&](const std::string& tmp) {
      write_frames(tmp, r.rec, 16, out_scale);
      if (inr) write_trajectories(tmp, ir);
    });
    if (!o->metrics.empty()) write_text(o->metrics, m.dump() + "\n");
    std::printf("reconstruct: %s, %d frame(s), %.2f s (%.2f ms per iteration)%s; wrote %s/\n", o->method.c_str(),
                d.meas.shape.frames, r.seconds, 1e3 * per_it, quality, o->out.c_str());
    exit_code = 0;
  });
}

}  // namespace stinr::cli
