// stinr reconstruct --psf FILE --meas DIR|FILE --method fista|fista-avg|fista-st|admm|wiener|udn|inr --out DIR
//   [--force] [--iters N] [--tv W] [--window W] [--mu1 --mu2 --mu3] [--lambda L] [--device D]
//   [--downsample F] [--psf-downsample F] [--bg B | --bg-region R0 R1 C0 C1] [--background FILE]
//   [--flip ud|lr|both] [--bgr] [--bayer P] [--bit-depth N] [--raw-packing csi2p10|csi2p12 [--raw-width W]]
//   [--gt DIR] [--metrics-json FILE] [--save npy] [--video mp4|gif [--fps F]]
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
#include "method_flags.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "pipeline/reconstruct.hpp"
#include "pipeline/result_json.hpp"
#include "prepare_flags.hpp"
#include "progress.hpp"
#include "checkpoint.hpp"
#include "reconstruct_output.hpp"
#include "shard_run.hpp"
#include "summary_file.hpp"
#include "run/checkpoint_file.hpp"
#include "interrupt.hpp"
#include "plan/plan.hpp"
#include "plan/plan_json.hpp"

namespace stinr::cli {
namespace {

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

Outputs plan_outputs(Flags& o, const std::vector<std::string>& inputs) {
  Outputs r{plan_output_folder(o.out, inputs, o.force, kMadeBy), std::nullopt, false};
  const OutputFolder& out = r.out;
  // A rerun over a finished output replaces it only when it finishes: an interrupted one puts
  // its frames beside it, in OUT.partial (planned now, so that nothing is refused then).
  r.partial = plan_partial_folder(out, inputs, kMadeBy);
  // The metrics file may sit directly in the output folder (written into it as it is built),
  // under a name the output does not use.
  if (!o.metrics.empty()) {  // not the output folder itself, nor a path stinr keeps beside it
    namespace fs = std::filesystem;
    std::string m = o.metrics;
    while (m.size() > 1 && m.back() == '/') m.pop_back();
    const fs::path mp = fs::weakly_canonical(fs::absolute(m));
    for (const char* beside : {"", ".checkpoint", ".partial", ".lock"})
      if (mp == fs::weakly_canonical(fs::absolute(out.path + beside)))
        bad_input("--metrics-json " + o.metrics + ": is " + (*beside ? "where stinr keeps --out's " + std::string(beside + 1) : "--out " + out.path + " itself") +
                  "; choose another name (nothing was run)");
  }
  if (!o.metrics.empty() && is_inside(o.metrics, out.path)) {
    const std::string name = std::filesystem::path(o.metrics).filename().string();
    if (std::filesystem::absolute(o.metrics).parent_path() != std::filesystem::absolute(out.path))
      bad_input("--metrics-json " + o.metrics + ": inside --out, it must be a file directly in " + out.path);
    if (is_output_name(name))
      bad_input("--metrics-json " + o.metrics + ": " + name + " is one of the files --out " + out.path +
                " holds; choose another name");
    r.metrics_inside = true;
  } else if (!o.metrics.empty()) {
    o.metrics = plan_output_file("--metrics-json", o.metrics, inputs, kMadeBy, o.force, "--force");
  }
  return r;
}

// The checkpoints into OUT.checkpoint/ (the INR's, and fista-st's also when the INR's plan runs
// it): the library's options and, as the command line's own, the arguments without them (the
// files, preprocessing and outputs). A checkpoint that cannot be written (disk full) costs only
// the work since the last one: said once, and the run goes on.
struct CheckpointHooks {
  pipeline::InrHooks inr;
  pipeline::BaselineHooks baseline;
};
CheckpointHooks checkpoint_hooks(const pipeline::Options& po, const Flags& o, const std::string& out, uint64_t hash,
                                 const run::CheckpointRecord* resume) {
  // STINR_TEST_KILL_AFTER_CHECKPOINT=N (tests only): the process dies as by SIGKILL right
  // after its Nth checkpoint, so that a test can stop a run at every checkpoint it writes.
  const char* kill_env = std::getenv("STINR_TEST_KILL_AFTER_CHECKPOINT");
  const long kill_after = kill_env ? std::strtol(kill_env, nullptr, 10) : 0;
  pipeline::Options recorded;  // the method's options only
  recorded.method = po.method, recorded.fista = po.fista, recorded.admm = po.admm, recorded.wiener = po.wiener;
  recorded.udn = po.udn, recorded.inr = po.inr;
  struct Writer {
    pipeline::Options opts;
    std::vector<std::string> caller;
    std::string path;
    long kill_after = 0, written = 0;
    bool warned = false;
    void operator()(run::CheckpointRecord r) {
      r.options = opts, r.caller = caller;
      try {
        write_checkpoint(path, r);
      } catch (const Error& e) {
        if (e.kind() != ErrorKind::WriteFailed) throw;
        if (!warned)
          std::fprintf(stderr, "warning: %s; the run goes on, and a resume would start from the last checkpoint written\n",
                       e.what());
        warned = true;
        return;
      }
      if (++written == kill_after) std::raise(SIGKILL);
    }
  };
  auto writer = std::make_shared<Writer>(Writer{recorded, caller_args(original_args()), out, kill_after});
  CheckpointHooks h;
  if (o.checkpoint_every != 0) {
    h.inr.checkpoint = [writer, hash](InrCheckpoint c) {
      c.inputs_hash = hash;
      run::CheckpointRecord r;
      r.state = std::move(c);
      (*writer)(std::move(r));
    };
    h.baseline.checkpoint = [writer, hash](pipeline::BaselineCheckpoint c) {
      c.inputs_hash = hash;
      run::CheckpointRecord r;
      r.baseline = std::move(c);
      (*writer)(std::move(r));
    };
  }
  h.inr.checkpoint_every = o.checkpoint_every;
  h.baseline.checkpoint_every = o.checkpoint_every;
  if (resume && !resume->baseline) h.inr.resume = &resume->state;
  if (resume && resume->baseline) h.baseline.resume = &*resume->baseline;
  return h;
}

// The method, its progress on stderr and SIGINT / SIGTERM: an interrupted run publishes its
// frames so far, marked partial, and ends with Error Interrupted (exit 130) saying what is kept.
pipeline::Result run_method(Backend& be, const DataPair& d, const pipeline::Options& po, const Outputs& outs, const Display& display) {
  const std::string& method = po.method;
  const bool udn = method == "udn";
  const OutputFolder& out = outs.out;
  const StderrObserver observer(&interrupt_flag());
  const InterruptScope signals;  // SIGINT / SIGTERM set the flag while the method runs
  try {
    return pipeline::reconstruct(be, d.psf, d.meas, po, observer.observer());
  } catch (pipeline::InrInterrupted& stop) {
    // The frames so far, marked partial; then exit 130.
    publish_partial(outs.partial.value_or(out), stop.partial.rec, method, display, [&](Json& m) { m.set("step", stop.step); });
    throw Error(ErrorKind::Interrupted, "interrupted at step " + std::to_string(stop.step) + " of frames from " +
                                            std::to_string(stop.window_f0) + (po.inr_hooks.checkpoint ? "; the state is in " +
                                            checkpoint_dir(out.path) + "/, continue with: stinr reconstruct --resume " +
                                            out.path : "; no checkpoint (--checkpoint-every 0)") +
                                            "; the frames so far are in " + partial_path(out, outs.partial));
  } catch (pipeline::BaselineInterrupted& stop) {
    // The frames so far, marked partial; then exit 130. The frame-by-frame methods keep no
    // checkpoint: a rerun (--window to go in batches) redoes them.
    const int F = d.meas.shape.frames;
    publish_partial(outs.partial.value_or(out), stop.partial.rec, method, display,
                    [&](Json& m) { m.set("frames_complete", stop.frames_done).set("iteration", stop.iteration); });
    const std::string done = stop.frames_done > 0 ? "frames 0-" + std::to_string(stop.frames_done - 1) + " are complete"
                                                  : "no frame is complete";
    throw Error(ErrorKind::Interrupted,
                "interrupted: " + done + (stop.frames_done < F ? ", the batch from frame " + std::to_string(stop.frames_done) +
                                                                     " stopped at iteration " + std::to_string(stop.iteration) +
                                                                     " of " + std::to_string(stop.partial.iterations)
                                                               : std::string()) +
                    "; the frames so far are in " + partial_path(out, outs.partial) + "; " +
                    (po.baseline_hooks.checkpoint ? "the state is in " + checkpoint_dir(out.path) +
                                                        "/, continue with: stinr reconstruct --resume " + out.path
                                                  : method + " keeps no checkpoint: rerun it" +
                                                        std::string(udn ? "" : ", with --window to go in batches")));
  }
}

// `reconstruct --resume OUT`: the checkpoint of OUT's run, for these inputs; its options replace
// the method's in po (the library's record, not the command line's).
run::CheckpointRecord read_resume(const Flags& o, const std::string& out, uint64_t hash, pipeline::Options& po, int frames) {
  const std::string& method = o.method;
  const bool inr = method == "inr";
  run::CheckpointRecord resume;
  if (!inr && method != "fista-st") bad_input("--resume " + o.resumed_from + ": " + method + " keeps no checkpoint (inr and fista-st do)");
  auto canon = [](std::string p) {  // "s/" (a shell's completion) is "s"
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    return std::filesystem::weakly_canonical(std::filesystem::absolute(p));
  };
  if (canon(o.resumed_from) != canon(out))
    bad_input("--resume " + o.resumed_from + ": its checkpoint belongs to the run writing " + out);
  resume = read_checkpoint(out);
  if (resume.options.method != method)
    bad_input("--resume " + o.resumed_from + ": the checkpoint is of a " + resume.options.method + " run");
  // The method's options are the checkpoint's (the library's record), not the command line's.
  resume.options.truth = std::move(po.truth), resume.options.truth_motion = std::move(po.truth_motion);
  resume.options.weights = std::move(po.weights);
  po = std::move(resume.options);
  pipeline::check_options(po, frames);
  if ((resume.baseline ? resume.baseline->inputs_hash : resume.state.inputs_hash) != hash)
    bad_input("--resume " + o.resumed_from + ": the inputs (" + o.psf + ", " + o.meas +
              ") changed since the checkpoint was written");
  return resume;
}

// reconstruct: 1. every option, 2. the outputs planned, 3. the data (and a resume's checkpoint),
// 4. the work, 5. the files.
void reconstruct_command(Flags& o) {
  stop_if_interrupted("before the run started");  // a signal while the command line was read
  // 1. Every option, before reading or writing anything.
  const std::string& method = o.method;
  const bool inr = method == "inr";
  // The INR and fista-st keep checkpoints (the other methods are fast enough to rerun).
  const bool keeps_checkpoints = inr || method == "fista-st";
  refuse_unless(keeps_checkpoints, bool(o.checkpoint_every), "--checkpoint-every", "--method inr or fista-st");
  check_in("--checkpoint-every", o.checkpoint_every, {0, 1e9});
  // The library's options: each method's own, from the table (a flag the method does not take is refused).
  pipeline::Options po = method_options(o.flags, method);
  if (o.save && *o.save != "npy") bad_input("--save '" + *o.save + "'" + origin("--save") + ": expected npy");
  if (o.fps && !o.video) bad_input("--fps " + num(*o.fps) + ": applies to --video (give --video mp4 or gif)");
  check_in("--fps", o.fps, {0.1, 240});
  if (o.video) check_video(*o.video);
  check_in("--display-gamma", o.display_gamma, {0.1, 10});
  check_in("--display-clip", o.display_clip, {0, 100, true});
  Display display;
  display.gamma = o.display_gamma.value_or(1), display.clip_percentile = o.display_clip.value_or(100);
  if (o.shard) po.shard = parse_shard(o, inr);
  if (!o.summary_out.empty() && (!o.check_only || !inr))
    bad_input("--summary-out " + o.summary_out + ": goes with --check-only and --method inr (the summary a shard's --summary reads)");
  if (!o.summary.empty() && !o.shard) bad_input("--summary " + o.summary + ": goes with --shard K/N");
  pipeline::check_options(po);  // every value, before the data is read
  PrepareOptions prep = prepare_options(o.prep);
  if (o.check_only) return check_only(o, po, prep);
  // A shard given the video's summary reads only the frames its windows cover.
  std::optional<SummaryFile> summary;
  if (!o.summary.empty()) {
    summary = read_summary(o.summary);
    check_summary_inputs(*summary, o);
    const pipeline::WindowRange fr = pipeline::shard_frames(summary->summary, po.shard.index, po.shard.count);
    prep.first_frame = fr.first, prep.frame_count = fr.end - fr.first;
    o.summary_inputs = summary->inputs;
  }
  const std::vector<std::string> inputs = {o.psf, o.meas, o.gt, o.prep.dark, config_file(), o.summary};
  const Outputs outs = plan_outputs(o, inputs);
  const OutputFolder& out = outs.out;
  // One run at a time writes OUT (and its checkpoint): a second run or resume is refused now.
  const OutputLock lock(out.path);
  if (!out.recovered.empty()) std::fprintf(stderr, "stinr: %s\n", out.recovered.c_str());
  if (keeps_checkpoints && o.resumed_from.empty()) plan_checkpoint(out.path, inputs, o.force);
  if (keeps_checkpoints && !o.resumed_from.empty()) clean_checkpoint_temporaries(out.path);
  // 3. The data.
  DataPair d = [&] {  // a signal to the process group also ends a video's ffmpeg: said as the interrupt
    try {
      return load_pair(o.psf, o.meas, prep);
    } catch (const Error&) {
      stop_if_interrupted("while the data were read");
      throw;
    }
  }();
  stop_if_interrupted("after the data were read");
  if (summary) check_summary(*summary, d, o, prep.first_frame);
  const int frames = summary ? summary->summary.shape.frames : d.meas.shape.frames;  // the video's
  warn_about(d, method, o.meas);
  if (d.saturated > 0 && size_t(d.saturated) == d.meas.data.size())
    bad_input("--meas " + o.meas + ": every value is saturated (stored at the file's full scale): nothing is left to fit");
  pipeline::check_options(po, frames);  // frames per step against the video's length
  if (!o.gt.empty()) {
    po.truth = to_unit(read_frames(o.gt));
    if (!(po.truth.shape == d.meas.shape))
      bad_input("--gt " + o.gt + " is " + po.truth.shape.str() + " but the measurements are " + d.meas.shape.str());
    po.truth_motion = read_motion(o.gt);
  }
  if (d.saturated > 0) po.weights = d.weights;
  // The inputs' hash ties a checkpoint to the data it was made from (with a summary: its file and
  // the frames read).
  const uint64_t hash = !keeps_checkpoints ? 0 : summary ? hash_inputs({o.psf, o.summary, o.prep.dark, config_file()}) ^ run::hash_videos({&d.meas})
                                           : hash_inputs(inputs);
  run::CheckpointRecord resume;
  if (!o.resumed_from.empty()) {  // the checkpoint's options; the shard is the command line's (its caller arguments)
    const pipeline::Options::Shard shard = po.shard;
    resume = read_resume(o, out.path, hash, po, frames);
    po.shard = shard;
    if (resume.baseline)
      std::fprintf(stderr, "stinr: resuming %s from its checkpoint: iteration %d of window %d, %d window(s) finished\n",
                   out.path.c_str(), resume.baseline->state.k, resume.baseline->window + 1, resume.baseline->window);
    else
      std::fprintf(stderr, "stinr: resuming %s from its checkpoint: step %d of the window at frame %d, %zu window(s) finished\n",
                   out.path.c_str(), resume.state.state.k, resume.state.window_f0, resume.state.window_steps.size());
  }
  // A summary made with other options (a resume's: the checkpoint's) would give other windows.
  if (summary && summary->options.dump(0) != given_json(po).dump(0))
    bad_input("--summary " + o.summary + ": made with the options " + summary->options.dump(0) + ", this shard's are " +
              given_json(po).dump(0) + "; make the summary with the shards' options");
  // 4. The work.
  OpenedBackend ob = open_backend({o.device});
  Backend& be = *ob.backend;
  if (keeps_checkpoints) {
    CheckpointHooks h = checkpoint_hooks(po, o, out.path, hash, o.resumed_from.empty() ? nullptr : &resume);
    po.inr_hooks = std::move(h.inr), po.baseline_hooks = std::move(h.baseline);
  }
  if (summary) po.summary = &summary->summary;
  stop_if_interrupted("before the method started");
  const pipeline::Result r = run_method(be, d, po, outs, display);
  write_result(r, po, be, o, outs, display, d.meas.shape.frames);
}

}  // namespace

void add_reconstruct(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("reconstruct", "Reconstruct frames from DiffuserCam measurements");
  auto o = std::make_shared<Flags>();
  const char* kInput = "Input and preprocessing";
  const char* kOutput = "Output";
  const char* kRun = "Run control";
  cmd->add_option("--psf", o->psf, "PSF image (any normalisation)")->required()->group(kInput);
  cmd->add_option("--meas", o->meas, "Measurements: a folder of frames sorted by name, or one file")->required()->group(kInput);
  add_prepare_flags(cmd, o->prep);
  for (const PrepareSettingSpec& f : prepare_setting_specs()) cmd->get_option(f.flag)->group(kInput);
  cmd->add_option("--gt", o->gt, "Ground-truth frames: adds psnr_mean and ssim_mean to the metrics")->group(kInput);
  cmd->add_option("--method", o->method,
                  "fista (frame by frame, TV) | fista-avg (measurements averaged over --window) | fista-st (the frames of "
                  "each --window jointly, space-time TV) | admm (Antipa et al. 2018, TV) | wiener (closed form) | udn (an "
                  "untrained deep network per frame, the deep image prior) | inr (the space-time INR)")
      ->required()
      ->group("Method");
  add_method_flags(cmd, o->flags, "Method", "Method");
  add_method_flags(cmd, o->flags, "INR", "INR (--method inr)");
  add_method_flags(cmd, o->flags, "UDN", "UDN (--method udn)");
  cmd->add_option("--out", o->out, "Output folder for frame_000.png ... (new, empty, or one stinr made)")->required()->group(kOutput);
  cmd->add_flag("--force", o->force, "Replace an existing non-empty folder stinr did not make (never an input or above one)")
      ->group(kOutput);
  cmd->add_option("--metrics-json", o->metrics, "Write the metrics here")->group(kOutput);
  add_optional(cmd, "--save", o->save, "npy: also write OUT/recon.npy (float32, frames x H x W x channels, in the measurements' unit: "
                                      "A x = y with the PSF at sum 1; recon.json says so) and, for the INR, OUT/motion.npy "
                                      "(frames x H x W x 2: dx, dy in pixels to frame 0) in place of one motion_*.npy per frame")->group(kOutput);
  add_optional(cmd, "--video", o->video, "mp4 | gif: also write OUT/recon.mp4 or OUT/recon.gif of the frames (needs ffmpeg)")
      ->group(kOutput);
  add_optional(cmd, "--fps", o->fps, "--video: frames per second, [0.1, 240] (default 10)")->group(kOutput);
  add_optional(cmd, "--display-gamma", o->display_gamma,
               "PNG frames and video: shown value = scaled value^(1/G), [0.1, 10] (default 1: linear; 2.2 lifts dark captures)")
      ->group(kOutput);
  add_optional(cmd, "--display-clip", o->display_clip,
               "PNG frames and video: this percentile of the values maps to full scale, (0, 100] (default 100: the "
               "maximum; 99.9 keeps one bright spot from darkening a real capture)")
      ->group(kOutput);
  cmd->add_flag("--check-only", o->check_only,
                "Check every option and input as a run would (and print the INR's windows and shards), then stop; "
                "nothing is written")
      ->group(kRun);
  cmd->add_option("--summary", o->summary,
                  "--shard: the video's summary (--check-only --summary-out): the shard then reads only its windows' frames")
      ->group(kRun);
  cmd->add_option("--summary-out", o->summary_out,
                  "--check-only: write the video's summary for shards' --summary to FILE (- : stdout)")
      ->group(kRun);
  add_optional(cmd, "--shard", o->shard,
               "K/N: reconstruct only shard K (0-based) of N, a block of the INR's windows, into a shard folder --out; "
               "stinr merge joins the N folders into the run over every window, with the same bits (docs/scale.md)")
      ->group(kRun);
  cmd->add_option("--device", o->device, "auto (the fastest: a GPU, else the CPU backend) | cpu | vulkan | index | name")->group(kRun);
  add_optional(cmd, "--checkpoint-every", o->checkpoint_every,
               "inr, fista-st: write OUT.checkpoint/ every N steps or iterations (0 = never; default about every minute of work)")
      ->group(kRun);
  cmd->add_option("--resume", o->resumed_from,
                  "inr, fista-st: continue the run whose output folder is DIR from DIR.checkpoint/ (the other options come from "
                  "the checkpoint; only --device may be given)")
      ->group(kRun);
  cmd->footer(
      "Example (a capture of your own, the plan choosing the model):\n"
      "  stinr reconstruct --psf psf.tif --meas raw/ --bg corner --downsample 4 --method inr --out rec\n"
      "Every option is also a key of --config FILE (TOML, a [reconstruct] section); docs/options.md lists the methods' "
      "options.");
  cmd->callback([o, &exit_code] {
    reconstruct_command(*o);
    exit_code = 0;
  });
}

}  // namespace stinr::cli
