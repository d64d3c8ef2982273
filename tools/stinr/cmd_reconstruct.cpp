// stinr reconstruct --psf FILE --meas DIR|FILE --method fista|fista-avg|admm|wiener|inr --out DIR
//   [--force] [--iters N] [--tv W] [--window W] [--mu1 --mu2 --mu3] [--lambda L] [--device D]
//   [--downsample F] [--bg B] [--gt DIR] [--metrics-json FILE] [INR options]
// Every option is checked, and every output path planned (io/safe_output.hpp), before any work.
// The driver: it loads and normalises the data, runs the method (baselines.hpp), and writes
// the frames (16-bit, one scale for the whole video) and the metrics.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "backend/select.hpp"
#include "baselines.hpp"
#include "inr_run.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json.hpp"
#include "core/metrics.hpp"
#include "core/preprocess.hpp"
#include "io/dataset.hpp"
#include "inr/motion_field.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "options.hpp"
#include "result_check.hpp"
#include "checkpoint.hpp"
#include "interrupt.hpp"
#include "plan/plan.hpp"
#include "plan_json.hpp"

namespace stinr::cli {
namespace {

// The frames of an interrupted run, published like a result but marked partial (`progress`
// adds how far it got to the marker), scaled to their largest finite value.
void publish_partial(const OutputFolder& out, const Video& rec, const std::string& method,
                     const std::function<void(Json&)>& progress) {
  float pmax = 0;
  for (float v : rec.data) pmax = std::isfinite(v) ? std::max(pmax, v) : pmax;
  Json marker = Json::object();
  marker.set("made_by", "stinr reconstruct").set("method", method).set("partial", true);
  progress(marker);
  publish_folder(out, marker.dump() + "\n", [&](const std::string& tmp) {
    write_frames(tmp, rec, 16, pmax > 0 ? 1.f / pmax : 1.f);
  });
}

}  // namespace

void add_reconstruct(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("reconstruct", "Reconstruct frames from DiffuserCam measurements");
  struct Opts {
    std::string psf, meas, method, out, device, bg = "none", gt, metrics;
    bool force = false;
    std::optional<int> iters, window, downsample;
    std::optional<float> tv, lambda, mu1, mu2, mu3;
    InrSpec inr;
    std::optional<std::string> preset, motion;
    std::optional<int> patience, warm_start;
    std::optional<double> holdout;
    std::optional<uint64_t> seed;
    std::optional<int> checkpoint_every;
    std::string resumed_from;  // set by main() for `reconstruct --resume DIR`
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--psf", o->psf, "PSF image (any normalisation)")->required();
  cmd->add_option("--meas", o->meas, "Measurements: a folder of frames sorted by name, or one file")->required();
  cmd->add_option("--method", o->method,
                  "fista (frame by frame, TV) | fista-avg (measurements averaged over --window) | admm (Antipa et al. "
                  "2018, TV) | wiener (closed form) | inr (the space-time INR)")
      ->required();
  cmd->add_option("--out", o->out, "Output folder for frame_000.png ... (new, empty, or one stinr made)")->required();
  cmd->add_flag("--force", o->force, "Replace an existing non-empty folder stinr did not make (never an input or above one)");
  add_optional(cmd, "--iters", o->iters, "Iterations (fista, fista-avg, admm: default 200; inr: steps, default the preset's)");
  add_optional(cmd, "--preset", o->preset,
               "inr: auto (default: the model `stinr plan` chooses from the data) | small (Motion 2x32, Object 4x64) | "
               "medium (2x64, 4x128) | paper (2x64, 8x256) | tiny (2x16, 2x32)");
  add_optional(cmd, "--motion", o->motion, "inr: on | off: a Motion MLP, or one object for every frame (default the plan's: on for presets)");
  add_optional(cmd, "--patience", o->patience,
               "inr: stop a window when its loss has not fallen by 2% (above the noise floor, with auto) for this many "
               "steps, 0: never (the default)");
  add_optional(cmd, "--holdout", o->holdout,
               "inr: validation: hold this fraction of the measurement values out of the loss, keep the parameters where "
               "their loss was lowest and stop when it stops falling (0: off; default: the plan's 0.1 with auto, 0 with a preset)");
  add_optional(cmd, "--warm-start", o->warm_start,
               "inr: first fit the INR for this many steps to FISTA-TV's frames (the plan's weight; with a named preset "
               "the default weight), then to the measurements; 0: off (default: the plan's 500 with auto, 0 with a preset)");
  InrSpec& s = o->inr;
  add_optional(cmd, "--frames-per-step", s.frames_per_step, "inr: frames per optimisation step, 1..frames (default the preset's)");
  add_optional(cmd, "--enc-max-freq", s.enc_max_freq, "inr: the spatial encoding's highest frequency, in cycles across the image (a power of 2)");
  add_optional(cmd, "--lr-object", s.lr_object, "inr: Adam learning rate of the Object MLP, (0, 1] (default the preset's)");
  add_optional(cmd, "--lr-motion", s.lr_motion, "inr: Adam learning rate of the Motion MLP, (0, 1] (default the preset's)");
  add_optional(cmd, "--output", s.output, "inr: output activation sigmoid | relu | squareplus (default the preset's)");
  add_optional(cmd, "--coarse-to-fine", s.coarse_to_fine, "inr: fraction of the steps over which the spatial encoding's levels switch on, [0, 1] (0 = off)");
  add_optional(cmd, "--lr-decay", s.lr_decay, "inr: factor the learning rates reach by the last step, (0, 1] (default the preset's)");
  add_optional(cmd, "--ema", s.ema, "inr: render with a moving average of the parameters of this decay, [0, 1), 0 = off");
  add_optional(cmd, "--t-levels", s.t_levels, "inr: levels of the time encoding, 0..24 (default the preset's)");
  add_optional(cmd, "--motion-xy-levels", s.motion_xy_levels, "inr: levels of the Motion MLP's (x, y) encoding, 0..24, 0 = raw (x, y)");
  add_optional(cmd, "--seed", o->seed, "inr: seed of the initialisation and of the frame order (default 1)");
  add_optional(cmd, "--tv", o->tv,
               "fista, fista-avg, admm: TV weight. fista: mu in 1/2||Ax - y||^2 + mu TV(x), the PSF summing to 1 and the "
               "measurements scaled to a maximum of 1 (default " + num(kDefaultTvFista) + "); admm: the tutorial's tau, the PSF and "
               "each frame of unit L2 norm (default " + num(kDefaultTvAdmm) + ")");
  add_optional(cmd, "--mu1", o->mu1, "admm: penalty of v = Mx (default 1e-6)");
  add_optional(cmd, "--mu2", o->mu2, "admm: penalty of u = Psi x (default 1e-5)");
  add_optional(cmd, "--mu3", o->mu3, "admm: penalty of w = x, non-negativity (default 4e-5)");
  add_optional(cmd, "--lambda", o->lambda, "wiener: lambda in 1/2||Mx - y||^2 + lambda/2||x||^2, the PSF of unit L2 norm (default " +
                                               num(kDefaultWienerLambda) + ")");
  add_optional(cmd, "--window", o->window, "fista-avg: frames averaged together (0 = all); other methods: frames per batch (0 = all)");
  cmd->add_option("--device", o->device, "auto | cpu | vulkan | index | name");
  add_optional(cmd, "--downsample", o->downsample, "Box-downsample PSF and measurements by this factor (a power of two, 1-64; default 1)");
  cmd->add_option("--bg", o->bg, "Background: none | corner | VALUE")->capture_default_str();
  cmd->add_option("--gt", o->gt, "Ground-truth frames: adds psnr_mean and ssim_mean to the metrics");
  cmd->add_option("--metrics-json", o->metrics, "Write the metrics here");
  add_optional(cmd, "--checkpoint-every", o->checkpoint_every,
               "inr: write OUT.checkpoint/ every N steps (0 = never; default about every minute of work)");
  cmd->add_option("--resume", o->resumed_from,
                  "inr: continue the run whose output folder is DIR from DIR.checkpoint/ (the other options come from "
                  "the checkpoint; only --device may be given)");
  cmd->callback([o, &exit_code] {
    // 1. Every option, before reading or writing anything.
    const std::string& method = o->method;
    const bool inr = method == "inr";
    if (!inr && !is_baseline(method))
      bad_input("--method '" + method + "'" + origin("--method") + ": expected fista, fista-avg, admm, wiener or inr");
    InrSpec& spec = o->inr;
    for (auto [flag, given] : {std::pair{"--frames-per-step", bool(spec.frames_per_step)}, {"--enc-max-freq", bool(spec.enc_max_freq)},
                               {"--lr-object", bool(spec.lr_object)}, {"--lr-motion", bool(spec.lr_motion)}, {"--output", bool(spec.output)},
                               {"--coarse-to-fine", bool(spec.coarse_to_fine)}, {"--lr-decay", bool(spec.lr_decay)}, {"--ema", bool(spec.ema)},
                               {"--t-levels", bool(spec.t_levels)}, {"--motion-xy-levels", bool(spec.motion_xy_levels)},
                               {"--preset", bool(o->preset)}, {"--seed", bool(o->seed)}, {"--checkpoint-every", bool(o->checkpoint_every)},
                               {"--motion", bool(o->motion)}, {"--patience", bool(o->patience)},
                               {"--warm-start", bool(o->warm_start)}, {"--holdout", bool(o->holdout)}})
      refuse_unless(inr, given, flag, "--method inr");
    check_in("--checkpoint-every", o->checkpoint_every, {0, 1e9});
    check_in("--patience", o->patience, {0, 1e9});
    check_in("--warm-start", o->warm_start, {0, 1e7});
    check_in("--holdout", o->holdout, {0, 0.5});
    if (o->motion) {
      if (*o->motion != "on" && *o->motion != "off")
        bad_input("--motion '" + *o->motion + "'" + origin("--motion") + ": expected on or off");
      spec.motion = *o->motion == "on";
    }
    refuse_unless(method != "wiener", bool(o->iters), "--iters", "fista, fista-avg, admm and inr");
    refuse_unless(method == "fista" || method == "fista-avg" || method == "admm", bool(o->tv), "--tv", "fista, fista-avg and admm");
    refuse_unless(method == "wiener", bool(o->lambda), "--lambda", "--method wiener");
    for (auto [flag, v] : {std::pair{"--mu1", &o->mu1}, {"--mu2", &o->mu2}, {"--mu3", &o->mu3}}) {
      refuse_unless(method == "admm", bool(*v), flag, "--method admm");
      check_in(flag, *v, {0, 1e6, true});
    }
    check_in("--tv", o->tv, {0, 1e6});
    check_in("--lambda", o->lambda, {0, 1e12, true});
    check_in("--iters", o->iters, {1, 1e7});
    check_in("--window", o->window, {0, 1e9});
    if (o->downsample) check_downsample_factor(*o->downsample, "--downsample " + std::to_string(*o->downsample) + origin("--downsample"));
    if (o->preset) spec.preset = *o->preset;
    if (o->seed) spec.seed = *o->seed;
    spec.iters = o->iters;
    spec.window = o->window.value_or(0);
    if (inr) resolve_inr_config(spec, 1000000);  // every INR value, before the data is read
    const Background bg = parse_background(o->bg);
    const std::vector<std::string> inputs = {o->psf, o->meas, o->gt, config_file()};
    // 2. The outputs: planned (refused, nothing touched) before any work.
    const OutputFolder out = plan_output_folder(o->out, inputs, o->force);
    // The metrics file may sit directly in the output folder (written after it is published).
    if (!o->metrics.empty() && is_inside(o->metrics, out.path)) {
      if (std::filesystem::path(o->metrics).filename() == kMarker ||
          std::filesystem::absolute(o->metrics).parent_path() != std::filesystem::absolute(out.path))
        bad_input("--metrics-json " + o->metrics + ": inside --out, it must be a file directly in " + out.path);
    } else if (!o->metrics.empty()) {
      o->metrics = plan_output_file("--metrics-json", o->metrics, inputs);
    }
    // 3. The data.
    DataPair d = load_pair(o->psf, o->meas, {bg, o->downsample.value_or(1)});
    std::optional<Plan> plan;
    if (inr && spec.preset == "auto") {  // the model from the data (stinr plan), printed first
      plan = make_plan(d.meas, d.saturated);
      spec.base = plan_config(*plan);
      if (!o->window) spec.window = plan->window;
      std::fprintf(stderr, "plan (--preset auto; `stinr plan` explains, options override):\n");
      for (const auto& r : plan->reasons) std::fprintf(stderr, "  - %s\n", r.c_str());
    }
    spec.holdout = o->holdout.value_or(0);
    spec.patience = o->patience.value_or(0);  // off by default: it measured worse (docs/inr.md)
    if (inr) resolve_inr_config(spec, d.meas.shape.frames);  // frames per step against the video's length
    Video gt;
    if (!o->gt.empty()) {
      gt = to_unit(read_frames(o->gt));
      if (!(gt.shape == d.meas.shape))
        bad_input("--gt " + o->gt + " is " + gt.shape.str() + " but the measurements are " + d.meas.shape.str());
    }
    if (d.saturated > 0) {
      std::fprintf(stderr, "warning: %ld measurement value(s) (%.2f%%) are saturated (stored at the file's full scale): %s\n",
                   d.saturated, 100.0 * double(d.saturated) / double(d.meas.data.size()),
                   method == "admm" || method == "wiener" ? "--method admm and wiener use them as measured; fista and inr leave them out"
                                                          : "they are left out of the loss");
      spec.weights = d.weights;
    }
    // One scale for the whole video: measurements to a maximum of 1.
    const float ymax = max_value(d.meas);
    if (!(ymax > 0)) bad_input(o->meas + ": the measurements are all zero (after background subtraction?)");
    for (float& v : d.meas.data) v /= ymax;
    if (plan) {  // the loss's noise floor: Poisson variance g x mean per value, g in these units
      double mean = 0;
      for (float v : d.meas.data) mean += std::max(double(v), 0.0);
      spec.noise_floor = plan->noise.gain / ymax * mean / double(std::max<size_t>(1, d.meas.data.size()));
    }

    // The inputs' hash ties a checkpoint to the data it was made from.
    const uint64_t hash = inr ? hash_inputs(inputs) : 0;
    InrCheckpoint resume;
    if (!o->resumed_from.empty()) {
      if (!inr) bad_input("--resume " + o->resumed_from + ": the checkpoint is not of an INR run");
      if (std::filesystem::weakly_canonical(std::filesystem::absolute(o->resumed_from)) !=
          std::filesystem::weakly_canonical(std::filesystem::absolute(out.path)))
        bad_input("--resume " + o->resumed_from + ": its checkpoint belongs to the run writing " + out.path);
      resume = read_checkpoint(out.path);
      if (resume.inputs_hash != hash)
        bad_input("--resume " + o->resumed_from + ": the inputs (" + o->psf + ", " + o->meas +
                  ") changed since the checkpoint was written");
    }
    // 4. The work.
    OpenedBackend ob = open_backend({o->device});
    Backend& be = *ob.backend;
    BaselineResult r;
    InrResult ir;
    BaselineSpec bs;  // the ADMM penalties default to the spec's (the tutorial's)
    bs.weights = d.weights;
    bs.mu1 = o->mu1.value_or(bs.mu1), bs.mu2 = o->mu2.value_or(bs.mu2), bs.mu3 = o->mu3.value_or(bs.mu3);
    // The plan's solver (src/plan): the INR where it measured best; a static scene's one object
    // from the mean of every frame; bright frames frame by frame. --motion forces the INR.
    const std::string solver = plan && !spec.motion ? plan->solver : std::string("inr");
    const bool inr_model = inr && solver == "inr";
    if (inr && !inr_model)
      std::fprintf(stderr, "plan: reconstructing with %s (%s); --motion on|off runs the INR instead\n", solver.c_str(),
                   solver == "fista-avg" ? "one object from the mean of all frames" : "frame by frame");
    if (inr_model) {
      InrHooks hooks;
      const std::vector<std::string> args = original_args();
      hooks.checkpoint = [&](InrCheckpoint c) {
        c.inputs_hash = hash;
        write_checkpoint(out.path, args, c);
      };
      hooks.checkpoint_every = o->checkpoint_every.value_or(-1);
      if (hooks.checkpoint_every == 0) hooks.checkpoint = nullptr;
      hooks.resume = o->resumed_from.empty() ? nullptr : &resume;
      hooks.interrupt = &interrupt_flag();
      if (plan) {  // the plan's fitting: warm start and validation (options override)
        apply_plan(be, d.psf, d.meas, *plan, o->holdout, o->warm_start, spec);
      } else if (o->warm_start.value_or(0) > 0) {  // FISTA-TV frame by frame, the INR's first target
        spec.warm_start = warm_start_frames(be, d.psf, d.meas, kDefaultTvFista, spec.weights);
        spec.warm_start_steps = *o->warm_start;
      }
      const InterruptScope signals;  // SIGINT / SIGTERM set the flag while the INR runs
      try {
        ir = run_inr(be, d.psf, d.meas, spec, hooks);
      } catch (InrInterrupted& stop) {
        // The frames so far, marked partial; then exit 130.
        publish_partial(out, stop.partial.rec, method, [&](Json& m) { m.set("step", stop.step); });
        throw Error(ErrorKind::Interrupted, "interrupted at step " + std::to_string(stop.step) + " of frames from " +
                                                std::to_string(stop.window_f0) + (hooks.checkpoint ? "; the state is in " +
                                                checkpoint_dir(out.path) + "/, continue with: stinr reconstruct --resume " +
                                                out.path : "; no checkpoint (--checkpoint-every 0)") +
                                                "; the frames so far are in " + out.path + "/");
      }
      r.rec = ir.rec;
      r.seconds = ir.seconds;
      r.iterations = ir.steps / std::max(1, ir.windows);
      r.batches = ir.windows;
      r.residual = ir.residual;
    } else {
      bs.method = inr ? solver : method;
      bs.iters = o->iters.value_or(200);
      bs.tv = o->tv.value_or(inr ? plan->tv : -1.f);
      bs.lambda = o->lambda.value_or(-1);
      bs.window = inr && solver == "fista-avg" ? 0 : spec.window;
      bs.interrupt = &interrupt_flag();
      const InterruptScope signals;  // SIGINT / SIGTERM set the flag while the method runs
      try {
        r = run_baseline(be, d.psf, d.meas, bs);
      } catch (BaselineInterrupted& stop) {
        // The frames so far, marked partial; then exit 130. The frame-by-frame methods keep no
        // checkpoint: a rerun (--window to go in batches) redoes them.
        const int F = d.meas.shape.frames;
        publish_partial(out, stop.partial.rec, method,
                        [&](Json& m) { m.set("frames_complete", stop.frames_done).set("iteration", stop.iteration); });
        const std::string done = stop.frames_done > 0 ? "frames 0-" + std::to_string(stop.frames_done - 1) + " are complete"
                                                      : "no frame is complete";
        throw Error(ErrorKind::Interrupted,
                    "interrupted: " + done + (stop.frames_done < F ? ", the batch from frame " + std::to_string(stop.frames_done) +
                                                                         " stopped at iteration " +
                                                                         std::to_string(stop.iteration) + " of " +
                                                                         std::to_string(bs.iters) : std::string()) +
                        "; the frames so far are in " + out.path + "/ (" + method +
                        " keeps no checkpoint: rerun it, with --window to go in batches)");
      }
    }
    // 5. A result that is no reconstruction is a failure (exit 3), never written as one.
    check_result(method, r.rec, r.residual, inr_model ? zero_residual(d.meas) : r.zero_residual);
    if (inr_model) check_trajectories(ir);
    // Negative values (ADMM's x before it meets its non-negative split, Wiener's ringing) are
    // clipped at 0 when written; the scale maps the largest value to full scale.
    float xmax = 0;
    for (float v : r.rec.data) xmax = std::max(xmax, v);
    const float out_scale = xmax > 0 ? 1.f / xmax : 1.f;
    const double per_it = r.seconds / (double(r.iterations) * r.batches);

    Json m = Json::object();
    m.set("method", method).set("backend", be.kind_name()).set("device", be.device_name());
    m.set("iterations", r.iterations).set("window", spec.window > 0 ? std::min(spec.window, d.meas.shape.frames) : d.meas.shape.frames);
    m.set("frames", d.meas.shape.frames).set("saturated_values", double(d.saturated));
    if (method == "wiener") m.set("lambda", double(r.lambda));
    else if (!inr) m.set("tv", double(r.tv));
    if (inr && !inr_model) m.set("preset", "auto").set("solver", solver).set("plan", plan_json(*plan));
    if (inr_model) {
      const InrConfig& c = ir.config;
      m.set("preset", spec.preset).set("parameters", double(ir.parameters)).set("seconds_per_step", ir.seconds_per_step);
      m.set("frames_per_step", c.frames_per_step).set("enc_levels", c.enc_levels).set("enc_max_freq", 1 << std::max(0, c.enc_levels - 1));
      m.set("t_levels", c.t_levels).set("lr_object", double(c.lr_object)).set("lr_motion", double(c.lr_motion));
      m.set("lr_decay", double(c.lr_decay)).set("ema", double(c.ema)).set("motion_xy_levels", c.motion_xy_levels);
      m.set("inr_output_scale", double(c.output_scale)).set("seed", double(spec.seed)).set("loss", ir.final_loss);
      m.set("noise_floor", spec.noise_floor).set("holdout", spec.holdout).set("held_out_step", ir.held_out_step);
      m.set("rollbacks", ir.rollbacks).set("steps", ir.steps).set("early_stops", ir.early_stops).set("motion", c.motion);
      m.set("object", std::to_string(c.object_depth) + "x" + std::to_string(c.object_width));
      if (plan) m.set("plan", plan_json(*plan));
    }
    if (method == "admm") m.set("mu1", double(bs.mu1)).set("mu2", double(bs.mu2)).set("mu3", double(bs.mu3));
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
    // The motion as a reference field (to frame 0), when one window holds every frame: windows
    // have their own object coordinates, so later ones cannot be related to frame 0.
    Video motion;
    if (inr_model && ir.config.motion && ir.windows == 1) motion = reference_field(ir.motion, 0);
    if (!motion.data.empty() && !o->gt.empty()) {
      const Video true_motion = read_motion(o->gt);
      if (!true_motion.data.empty() && true_motion.shape == motion.shape) {
        const ObjectMotionError e = object_motion_error(motion, true_motion, gt);
        m.set("motion_epe_px", e.estimate.mean_px).set("motion_epe_zero_px", e.zero_px);
      }
    }
    Json marker = Json::object();
    marker.set("made_by", "stinr reconstruct").set("method", method).set("psf", o->psf).set("meas", o->meas);
    publish_folder(out, marker.dump() + "\n", [&](const std::string& tmp) {
      write_frames(tmp, r.rec, 16, out_scale);
      if (plan) write_text(tmp + "/plan.json", plan_json(*plan).dump() + "\n");
      if (inr_model) {
        write_trajectories(tmp, ir);
        if (!motion.data.empty()) write_motion(tmp, motion);
        write_floats(tmp + "/parameters.f32", ir.parameter_values);
      }
    });
    if (inr_model) {  // the run is complete: its checkpoint is no longer needed
      std::error_code ec;
      std::filesystem::remove_all(checkpoint_dir(out.path), ec);
    }
    if (!o->metrics.empty()) write_text(o->metrics, m.dump() + "\n");
    std::printf("reconstruct: %s, %d frame(s), %.2f s (%.2f ms per iteration)%s; wrote %s/\n", method.c_str(),
                d.meas.shape.frames, r.seconds, 1e3 * per_it, quality, out.path.c_str());
    exit_code = 0;
  });
}

}  // namespace stinr::cli
