// stinr reconstruct --psf FILE --meas DIR|FILE --method fista|fista-avg|admm|wiener|udn|inr --out DIR
//   [--force] [--iters N] [--tv W] [--window W] [--mu1 --mu2 --mu3] [--lambda L] [--device D]
//   [--downsample F] [--psf-downsample F] [--bg B | --bg-region R0 R1 C0 C1] [--background FILE]
//   [--flip ud|lr|both] [--bgr] [--gt DIR] [--metrics-json FILE] [--save npy] [--video mp4|gif [--fps F]]
//   [--display-gamma G] [--display-clip P] [INR options]
// Every option is checked, and every output path planned (io/safe_output.hpp), before any work.
// Only parsing and writing: the options go into pipeline::Options, pipeline::reconstruct does
// the work, and this writes the frames (16-bit, one display scale for the whole video), the
// loss history, the arrays and video asked for, and the metrics.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>

#include "backend/select.hpp"
#include "commands.hpp"
#include "core/display.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/json.hpp"
#include "core/metrics.hpp"
#include "core/preprocess.hpp"
#include "io/dataset.hpp"
#include "io/image_io.hpp"
#include "io/safe_output.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "pipeline/reconstruct.hpp"
#include "prepare_flags.hpp"
#include "progress.hpp"
#include "checkpoint.hpp"
#include "interrupt.hpp"
#include "plan/plan.hpp"
#include "plan/plan_json.hpp"

namespace stinr::cli {
namespace {

constexpr const char* kMadeBy = "stinr reconstruct";  // the maker its folders and metrics record

std::string partial_path(const OutputFolder& out, const std::optional<OutputFolder>& partial) {
  return partial ? partial->path + "/ (" + out.path + "/ still holds the earlier result)" : out.path + "/";
}

// The frames of an interrupted run, published like a result but marked partial (`progress`
// adds how far it got to the marker), scaled to their largest finite value.
void publish_partial(const OutputFolder& out, const Video& rec, const std::string& method, const Display& display,
                     const std::function<void(Json&)>& progress) {
  Video finite = rec;
  for (float& v : finite.data) v = std::isfinite(v) ? v : 0.f;
  Json marker = Json::object();
  marker.set("made_by", kMadeBy).set("method", method).set("partial", true);
  progress(marker);
  publish_folder(out, marker.dump() + "\n", [&](const std::string& tmp) {
    write_frames(tmp, display_frames(finite, display), 16, 1.f);
  });
}

}  // namespace

void add_reconstruct(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("reconstruct", "Reconstruct frames from DiffuserCam measurements");
  struct Opts {
    std::string psf, meas, method, out, device, gt, metrics;
    bool force = false;
    PrepareFlags prep;
    std::optional<int> iters, window;
    std::optional<float> tv, lambda, mu1, mu2, mu3, lr;
    bool udn_warm_start = false;
    std::optional<std::string> noise_stop;
    pipeline::InrOptions inr;
    std::optional<std::string> motion, save, video;
    std::optional<double> display_gamma, display_clip, fps;
    std::optional<int> checkpoint_every;
    std::string resumed_from;  // set by main() for `reconstruct --resume DIR`
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--psf", o->psf, "PSF image (any normalisation)")->required();
  cmd->add_option("--meas", o->meas, "Measurements: a folder of frames sorted by name, or one file")->required();
  cmd->add_option("--method", o->method,
                  "fista (frame by frame, TV) | fista-avg (measurements averaged over --window) | admm (Antipa et al. "
                  "2018, TV) | wiener (closed form) | udn (an untrained deep network per frame, the deep image prior) | inr "
                  "(the space-time INR)")
      ->required();
  cmd->add_option("--out", o->out, "Output folder for frame_000.png ... (new, empty, or one stinr made)")->required();
  cmd->add_flag("--force", o->force, "Replace an existing non-empty folder stinr did not make (never an input or above one)");
  add_optional(cmd, "--iters", o->iters,
               "Iterations (fista, fista-avg, admm: default 200; udn: Adam steps a frame and inr: steps, default the preset's)");
  add_optional(cmd, "--preset", o->inr.preset,
               "udn: udn-small (default: 4 scales of 16 channels, 1000 steps a frame at lr 1e-2) | udn-paper (5 scales of 128, "
               "2000 steps at 1e-3). "
               "inr: auto (default: the model `stinr plan` chooses from the data) | fast (a hash grid whose finest level "
               "follows the noise level, Object 2x64, Motion 2x32) | small (Motion 2x32, Object 4x64) | "
               "medium (2x64, 4x128) | paper (2x64, 8x256) | tiny (2x16, 2x32)");
  add_optional(cmd, "--motion", o->motion, "inr: on | off: a Motion MLP, or one object for every frame (default the plan's: on for presets)");
  add_optional(cmd, "--patience", o->inr.patience,
               "inr: stop a window when its loss has not fallen by 2% (above the noise floor, with auto) for this many "
               "steps, 0: never (the default)");
  add_optional(cmd, "--holdout", o->inr.holdout,
               "inr: validation: hold this fraction of the measurement values out of the loss, keep the parameters where "
               "their loss was lowest and stop when it stops falling (0: off; default: the plan's 0.1 with auto, 0 with a preset)");
  add_optional(cmd, "--warm-start", o->inr.warm_start,
               "inr: first fit the INR for this many steps to FISTA-TV's frames (the plan's weight; with a named preset "
               "the default weight), then to the measurements; 0: off (default: the plan's 500 with auto, 0 with a preset)");
  pipeline::InrOptions& s = o->inr;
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
  add_optional(cmd, "--object-grid", s.object_grid,
               "inr: a hash-grid encoding for the Object MLP whose finest level has this many cells a side (0: the "
               "sinusoidal encoding; default the preset's: fast's follows the noise level, others 0)");
  add_optional(cmd, "--motion-grid", s.motion_grid,
               "inr: a hash-grid encoding of (x, y, t) for the Motion MLP, finest level this many cells a side (0: sinusoidal, the default)");
  add_optional(cmd, "--lr-grid", s.lr_grid, "inr: Adam learning rate of the hash grids' tables, (0, 1] (default 0.01)");
  add_optional(cmd, "--seed", s.seed, "inr, udn: seed of the initialisation (inr: and of the frame order; default 1)");
  add_optional(cmd, "--lr", o->lr, "udn: Adam's learning rate, (0, 1] (default the preset's)");
  add_optional(cmd, "--noise-stop", o->noise_stop,
               "udn: on | off (default): stop a frame once its data residual reaches what the measured noise alone "
               "leaves (the discrepancy principle), before the network fits the noise");
  cmd->add_flag("--udn-warm-start", o->udn_warm_start,
                "udn: start each frame from the previous frame's weights instead of fresh ones (default off)");
  add_optional(cmd, "--tv", o->tv,
               "fista, fista-avg, admm, inr: TV weight. fista: mu in 1/2||Ax - y||^2 + mu TV(x), the PSF summing to 1 and the "
               "measurements scaled to a maximum of 1 (default " + num(pipeline::kDefaultTvFista) + "); inr: the same mu on every "
               "rendered frame (default the plan's); admm: the tutorial's tau, the PSF and "
               "each frame of unit L2 norm (default " + num(pipeline::kDefaultTvAdmm) + ")");
  add_optional(cmd, "--tv-factor", o->inr.tv_factor,
               "inr: the TV prior's weight as a multiple of the plan's frame-by-frame FISTA-TV weight (instead of --tv)");
  add_optional(cmd, "--motion-prior", o->inr.motion_prior,
               "inr: weight of the motion prior, a Gaussian of standard deviation 1/sqrt(W) pixels on (dx, dy) "
               "against the measurements' noise (0: off; default the plan's; needs --preset auto)");
  add_optional(cmd, "--motion-tv", o->inr.motion_tv,
               "inr: weight of the motion-TV prior, a Laplacian of scale 1/W pixels on the movement between "
               "consecutive frames against the measurements' noise (0: off; default the plan's; needs --preset auto)");
  add_optional(cmd, "--motion-gate", o->inr.motion_gate,
               "inr: a static/dynamic split: the motion gated on a coarse grid, the gates' mean weighed W x the measurements' "
               "noise, so a part moves only where the data pay for it (0: off; default the plan's, off: measured "
               "worse, docs/inr.md)");
  add_optional(cmd, "--mu1", o->mu1, "admm: penalty of v = Mx (default 1e-6)");
  add_optional(cmd, "--mu2", o->mu2, "admm: penalty of u = Psi x (default 1e-5)");
  add_optional(cmd, "--mu3", o->mu3, "admm: penalty of w = x, non-negativity (default 4e-5)");
  add_optional(cmd, "--lambda", o->lambda, "wiener: lambda in 1/2||Mx - y||^2 + lambda/2||x||^2, the PSF of unit L2 norm (default " +
                                               num(pipeline::kDefaultWienerLambda) + ")");
  add_optional(cmd, "--window", o->window, "fista-avg: frames averaged together (0 = all); other methods: frames per batch (0 = all)");
  cmd->add_option("--device", o->device, "auto | cpu | vulkan | index | name");
  add_optional(cmd, "--precision", o->inr.precision,
               "inr: fp32 (default) | fp16: the MLPs' weights and hidden activations stored as halves, sums in fp32 "
               "(docs/inr.md, \"Half-precision storage\")");
  add_prepare_flags(cmd, o->prep);
  cmd->add_option("--gt", o->gt, "Ground-truth frames: adds psnr_mean and ssim_mean to the metrics");
  cmd->add_option("--metrics-json", o->metrics, "Write the metrics here");
  add_optional(cmd, "--save", o->save, "npy: also write OUT/recon.npy (float32, frames x H x W x channels, unscaled) and, "
                                      "for the INR, OUT/motion.npy (frames x H x W x 2: dx, dy in pixels to frame 0)");
  add_optional(cmd, "--video", o->video, "mp4 | gif: also write OUT/recon.mp4 or OUT/recon.gif of the frames (needs ffmpeg)");
  add_optional(cmd, "--fps", o->fps, "--video: frames per second, [0.1, 240] (default 10)");
  add_optional(cmd, "--display-gamma", o->display_gamma,
               "PNG frames and video: shown value = scaled value^(1/G), [0.1, 10] (default 1: linear; 2.2 lifts dark captures)");
  add_optional(cmd, "--display-clip", o->display_clip,
               "PNG frames and video: this percentile of the values maps to full scale, (0, 100] (default 100: the "
               "maximum; 99.9 keeps one bright spot from darkening a real capture)");
  add_optional(cmd, "--checkpoint-every", o->checkpoint_every,
               "inr: write OUT.checkpoint/ every N steps (0 = never; default about every minute of work)");
  cmd->add_option("--resume", o->resumed_from,
                  "inr: continue the run whose output folder is DIR from DIR.checkpoint/ (the other options come from "
                  "the checkpoint; only --device may be given)");
  cmd->callback([o, &exit_code] {
    // 1. Every option, before reading or writing anything.
    const std::string& method = o->method;
    const bool inr = method == "inr";
    pipeline::InrOptions& io = o->inr;
    for (auto [flag, given] : {std::pair{"--frames-per-step", bool(io.frames_per_step)}, {"--enc-max-freq", bool(io.enc_max_freq)},
                               {"--lr-object", bool(io.lr_object)}, {"--lr-motion", bool(io.lr_motion)}, {"--output", bool(io.output)},
                               {"--coarse-to-fine", bool(io.coarse_to_fine)}, {"--lr-decay", bool(io.lr_decay)}, {"--ema", bool(io.ema)},
                               {"--t-levels", bool(io.t_levels)}, {"--motion-xy-levels", bool(io.motion_xy_levels)},
                               {"--object-grid", bool(io.object_grid)}, {"--motion-grid", bool(io.motion_grid)}, {"--lr-grid", bool(io.lr_grid)}, {"--precision", bool(io.precision)},
                               {"--checkpoint-every", bool(o->checkpoint_every)},
                               {"--motion", bool(o->motion)}, {"--patience", bool(io.patience)},
                               {"--warm-start", bool(io.warm_start)}, {"--holdout", bool(io.holdout)},
                               {"--tv-factor", bool(io.tv_factor)}, {"--motion-prior", bool(io.motion_prior)},
                               {"--motion-tv", bool(io.motion_tv)}, {"--motion-gate", bool(io.motion_gate)}})
      refuse_unless(inr, given, flag, "--method inr");
    const bool udn = method == "udn";
    for (auto [flag, given] : {std::pair{"--preset", bool(io.preset)}, {"--seed", bool(io.seed)}})
      refuse_unless(inr || udn, given, flag, "--method inr and udn");
    refuse_unless(udn, bool(o->lr), "--lr", "--method udn");
    refuse_unless(udn, o->udn_warm_start, "--udn-warm-start", "--method udn");
    refuse_unless(udn, bool(o->noise_stop), "--noise-stop", "--method udn");
    if (o->noise_stop && *o->noise_stop != "on" && *o->noise_stop != "off")
      bad_input("--noise-stop '" + *o->noise_stop + "'" + origin("--noise-stop") + ": expected on or off");
    refuse_unless(!udn, bool(o->window), "--window", "fista, fista-avg, admm, wiener and inr (udn fits each frame on its own)");
    check_in("--checkpoint-every", o->checkpoint_every, {0, 1e9});
    if (o->motion) {
      if (*o->motion != "on" && *o->motion != "off")
        bad_input("--motion '" + *o->motion + "'" + origin("--motion") + ": expected on or off");
      io.motion = *o->motion == "on";
    }
    refuse_unless(method != "wiener", bool(o->iters), "--iters", "fista, fista-avg, admm, udn and inr");
    refuse_unless(method == "fista" || method == "fista-avg" || method == "admm" || inr, bool(o->tv), "--tv",
                  "fista, fista-avg, admm and inr");
    refuse_unless(method == "wiener", bool(o->lambda), "--lambda", "--method wiener");
    for (auto [flag, v] : {std::pair{"--mu1", &o->mu1}, {"--mu2", &o->mu2}, {"--mu3", &o->mu3}})
      refuse_unless(method == "admm", bool(*v), flag, "--method admm");
    if (o->save && *o->save != "npy") bad_input("--save '" + *o->save + "'" + origin("--save") + ": expected npy");
    if (o->fps && !o->video) bad_input("--fps " + num(*o->fps) + ": applies to --video (give --video mp4 or gif)");
    check_in("--fps", o->fps, {0.1, 240});
    if (o->video) check_video(*o->video);
    check_in("--display-gamma", o->display_gamma, {0.1, 10});
    check_in("--display-clip", o->display_clip, {0, 100, true});
    Display display;
    display.gamma = o->display_gamma.value_or(1), display.clip_percentile = o->display_clip.value_or(100);
    // The library's options: each method's own struct (SettingError names a bad one by its flag).
    pipeline::Options po;
    po.method = method;
    po.fista = {o->iters, o->tv, o->window, std::nullopt};
    po.admm = {o->iters, o->tv, o->mu1, o->mu2, o->mu3, o->window};
    po.wiener = {o->lambda, o->window};
    if (udn)
      po.udn = {io.preset, o->iters, o->lr, o->udn_warm_start ? std::optional<bool>(true) : std::nullopt, io.seed,
                o->noise_stop ? std::optional<bool>(*o->noise_stop == "on") : std::nullopt};
    io.iters = o->iters;
    io.window = o->window;
    if (inr) io.tv = o->tv;
    po.inr = io;
    pipeline::check_options(po);  // every value, before the data is read
    const PrepareOptions prep = prepare_options(o->prep);
    const std::vector<std::string> inputs = {o->psf, o->meas, o->gt, o->prep.background, config_file()};
    // 2. The outputs: planned (refused, nothing touched) before any work.
    const OutputFolder out = plan_output_folder(o->out, inputs, o->force, kMadeBy);
    // A rerun over a finished output replaces it only when it finishes: an interrupted one puts
    // its frames beside it, in OUT.partial (planned now, so that nothing is refused then).
    const std::optional<OutputFolder> partial_out = plan_partial_folder(out, inputs, kMadeBy);
    // The metrics file may sit directly in the output folder (written into it as it is built),
    // under a name the output does not use.
    bool metrics_inside = false;
    if (!o->metrics.empty() && is_inside(o->metrics, out.path)) {
      const std::string name = std::filesystem::path(o->metrics).filename().string();
      if (std::filesystem::absolute(o->metrics).parent_path() != std::filesystem::absolute(out.path))
        bad_input("--metrics-json " + o->metrics + ": inside --out, it must be a file directly in " + out.path);
      if (is_output_name(name))
        bad_input("--metrics-json " + o->metrics + ": " + name + " is one of the files --out " + out.path +
                  " holds; choose another name");
      metrics_inside = true;
    } else if (!o->metrics.empty()) {
      o->metrics = plan_output_file("--metrics-json", o->metrics, inputs, kMadeBy, o->force, "--force");
    }
    // One run at a time writes OUT (and its checkpoint): a second run or resume is refused now.
    const OutputLock lock(out.path);
    if (!out.recovered.empty()) std::fprintf(stderr, "stinr: %s\n", out.recovered.c_str());
    if (inr && o->resumed_from.empty()) plan_checkpoint(out.path, inputs, o->force);
    if (inr && !o->resumed_from.empty()) clean_checkpoint_temporaries(out.path);
    // 3. The data.
    DataPair d = load_pair(o->psf, o->meas, prep);
    warn_about(d, method);
    if (d.saturated > 0 && size_t(d.saturated) == d.meas.data.size())
      bad_input("--meas " + o->meas + ": every value is saturated (stored at the file's full scale): nothing is left to fit");
    pipeline::check_options(po, d.meas.shape.frames);  // frames per step against the video's length
    if (!o->gt.empty()) {
      po.truth = to_unit(read_frames(o->gt));
      if (!(po.truth.shape == d.meas.shape))
        bad_input("--gt " + o->gt + " is " + po.truth.shape.str() + " but the measurements are " + d.meas.shape.str());
      po.truth_motion = read_motion(o->gt);
    }
    if (d.saturated > 0) po.weights = d.weights;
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
    if (inr) {
      pipeline::InrHooks& hooks = po.inr_hooks;
      const std::vector<std::string> args = original_args();
      // STINR_TEST_KILL_AFTER_CHECKPOINT=N (tests only): the process dies as by SIGKILL right
      // after its Nth checkpoint, so that a test can stop a run at every checkpoint it writes.
      const char* kill_env = std::getenv("STINR_TEST_KILL_AFTER_CHECKPOINT");
      const long kill_after = kill_env ? std::strtol(kill_env, nullptr, 10) : 0;
      // A checkpoint that cannot be written (disk full) costs only the work since the last one:
      // said once, and the run goes on.
      hooks.checkpoint = [hash, args, path = out.path, kill_after, written = 0L, warned = false](InrCheckpoint c) mutable {
        c.inputs_hash = hash;
        try {
          write_checkpoint(path, args, c);
        } catch (const Error& e) {
          if (e.kind() != ErrorKind::WriteFailed) throw;
          if (!warned)
            std::fprintf(stderr, "warning: %s; the run goes on, and a resume would start from the last checkpoint written\n",
                         e.what());
          warned = true;
          return;
        }
        if (++written == kill_after) std::raise(SIGKILL);
      };
      hooks.checkpoint_every = o->checkpoint_every.value_or(-1);
      if (hooks.checkpoint_every == 0) hooks.checkpoint = nullptr;
      hooks.resume = o->resumed_from.empty() ? nullptr : &resume;
    }
    const StderrObserver observer(&interrupt_flag());
    const InterruptScope signals;  // SIGINT / SIGTERM set the flag while the method runs
    pipeline::Result r;
    try {
      r = pipeline::reconstruct(be, d.psf, d.meas, po, observer.observer());
    } catch (pipeline::InrInterrupted& stop) {
      // The frames so far, marked partial; then exit 130.
      publish_partial(partial_out.value_or(out), stop.partial.rec, method, display, [&](Json& m) { m.set("step", stop.step); });
      throw Error(ErrorKind::Interrupted, "interrupted at step " + std::to_string(stop.step) + " of frames from " +
                                              std::to_string(stop.window_f0) + (po.inr_hooks.checkpoint ? "; the state is in " +
                                              checkpoint_dir(out.path) + "/, continue with: stinr reconstruct --resume " +
                                              out.path : "; no checkpoint (--checkpoint-every 0)") +
                                              "; the frames so far are in " + partial_path(out, partial_out));
    } catch (pipeline::BaselineInterrupted& stop) {
      // The frames so far, marked partial; then exit 130. The frame-by-frame methods keep no
      // checkpoint: a rerun (--window to go in batches) redoes them.
      const int F = d.meas.shape.frames;
      publish_partial(partial_out.value_or(out), stop.partial.rec, method, display,
                      [&](Json& m) { m.set("frames_complete", stop.frames_done).set("iteration", stop.iteration); });
      const std::string done = stop.frames_done > 0 ? "frames 0-" + std::to_string(stop.frames_done - 1) + " are complete"
                                                    : "no frame is complete";
      throw Error(ErrorKind::Interrupted,
                  "interrupted: " + done + (stop.frames_done < F ? ", the batch from frame " + std::to_string(stop.frames_done) +
                                                                       " stopped at iteration " + std::to_string(stop.iteration) +
                                                                       " of " + std::to_string(stop.partial.iterations)
                                                                 : std::string()) +
                      "; the frames so far are in " + partial_path(out, partial_out) + "; " + method + " keeps no checkpoint: rerun it" +
                      (udn ? "" : ", with --window to go in batches"));
    }
    // 5. The files. (A result that is no reconstruction was refused by the library: exit 3.)
    const bool inr_model = bool(r.inr);
    const double per_it = r.seconds / (double(std::max(1, r.iterations)) * std::max(1, r.batches));
    float shown_scale = 1;
    const Video shown = display_frames(r.frames, display, &shown_scale);
    Json m = Json::object();
    m.set("made_by", kMadeBy).set("method", method).set("backend", be.kind_name()).set("device", be.device_name());
    m.set("iterations", r.iterations).set("window", r.window);
    m.set("frames", d.meas.shape.frames).set("saturated_values", double(d.saturated));
    if (method == "wiener") m.set("lambda", double(r.lambda));
    else if (!inr) m.set("tv", double(r.tv));
    if (inr && !inr_model) m.set("preset", "auto").set("solver", r.solver).set("plan", plan_json(*r.plan));
    if (inr_model) {
      const pipeline::InrResult& ir = *r.inr;
      const InrConfig& c = ir.config;
      m.set("preset", io.preset.value_or("auto")).set("parameters", double(ir.parameters)).set("seconds_per_step", ir.seconds_per_step);
      m.set("frames_per_step", c.frames_per_step).set("enc_levels", c.enc_levels).set("enc_max_freq", 1 << std::max(0, c.enc_levels - 1));
      m.set("t_levels", c.t_levels).set("lr_object", double(c.lr_object)).set("lr_motion", double(c.lr_motion));
      m.set("lr_decay", double(c.lr_decay)).set("ema", double(c.ema)).set("motion_xy_levels", c.motion_xy_levels);
      m.set("inr_output_scale", double(c.output_scale)).set("seed", double(c.seed)).set("loss", ir.final_loss);
      m.set("noise_floor", r.noise_floor).set("holdout", r.holdout).set("held_out_step", ir.held_out_step);
      m.set("rollbacks", ir.rollbacks).set("steps", ir.steps).set("early_stops", ir.early_stops).set("motion", c.motion);
      m.set("object", std::to_string(c.object_depth) + "x" + std::to_string(c.object_width));
      m.set("precision", c.half_storage ? "fp16" : "fp32");
      m.set("object_grid", c.object_grid.finest()).set("motion_grid", c.motion && c.motion_grid.on() ? c.motion_grid.finest() : 0);
      if (c.object_grid.on() || c.motion_grid.on()) m.set("lr_grid", double(c.lr_grid));
      if (r.plan) m.set("plan", plan_json(*r.plan));
    }
    if (method == "admm") m.set("mu1", double(r.mu1)).set("mu2", double(r.mu2)).set("mu3", double(r.mu3));
    if (r.udn) {
      const UdnConfig& c = *r.udn;
      m.set("preset", c.preset).set("scales", c.scales).set("channels_down", c.down).set("channels_up", c.up);
      m.set("channels_skip", c.skip).set("input_channels", c.input_channels).set("lr", double(c.lr));
      m.set("warm_start", c.warm_start).set("noise_stop", c.noise_stop).set("seed", double(c.seed));
    }
    m.set("seconds_total", r.seconds).set("seconds_per_iteration", per_it);
    m.set("output_scale", double(shown_scale)).set("measurement_scale", double(r.measurement_scale)).set("data_residual", r.residual);
    m.set("display_gamma", display.gamma).set("display_clip", display.clip_percentile);
    char quality[96] = "";
    if (r.quality) {
      m.set("psnr_mean", r.quality->psnr_mean).set("ssim_mean", r.quality->ssim_mean).set("eval_scale", r.quality->scale);
      m.set("psnr_static", region_psnr(r.quality->static_region)).set("psnr_moving", region_psnr(r.quality->moving_region));
      std::snprintf(quality, sizeof quality, ", PSNR %.2f dB, SSIM %.4f", r.quality->psnr_mean, r.quality->ssim_mean);
    }
    if (r.motion_error) m.set("motion_epe_px", r.motion_error->estimate.mean_px).set("motion_epe_zero_px", r.motion_error->zero_px);
    Json marker = Json::object();
    marker.set("made_by", kMadeBy).set("method", method).set("psf", o->psf).set("meas", o->meas);
    publish_folder(out, marker.dump() + "\n", [&](const std::string& tmp) {
      write_frames(tmp, shown, 16, 1.f);
      write_loss(tmp, r.loss, inr_model ? "loss (mean squared error of a step's frames)" : "objective");
      if (r.plan) write_text(tmp + "/plan.json", plan_json(*r.plan).dump() + "\n");
      if (inr_model) {
        write_trajectories(tmp, *r.inr);
        if (!r.motion.data.empty() && r.batches == 1) write_motion(tmp, r.motion);  // to frame 0 (stinr eval reads it)
        write_floats(tmp + "/parameters.f32", r.inr->parameter_values);
      }
      if (o->save) {
        write_npy_video(tmp + "/recon.npy", r.frames);
        if (!r.motion.data.empty()) write_npy_video(tmp + "/motion.npy", r.motion);
      }
      if (o->video) write_video(tmp, *o->video, r.frames.shape.frames, o->fps.value_or(kVideoFps));
      if (metrics_inside) write_text(tmp + "/" + std::filesystem::path(o->metrics).filename().string(), m.dump() + "\n");
    });
    // The run is complete: its checkpoint and an earlier interrupted rerun's frames are no longer needed.
    if (inr_model) remove_checkpoint(out.path);
    remove_partial_folder(out, kMadeBy);
    if (!o->metrics.empty() && !metrics_inside) write_text(o->metrics, m.dump() + "\n");
    // Under the plan, --method inr may run a baseline (a still scene, bright data): say which ran.
    const std::string ran = r.solver.empty() || r.solver == method ? method : method + " (the plan ran " + r.solver + ")";
    std::printf("reconstruct: %s, %d frame(s), %.2f s (%.2f ms per iteration)%s; wrote %s/\n", ran.c_str(),
                d.meas.shape.frames, r.seconds, 1e3 * per_it, quality, out.path.c_str());
    exit_code = 0;
  });
}

}  // namespace stinr::cli
