#include "reconstruct_output.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <sys/resource.h>

#include "checkpoint.hpp"
#include "core/version.hpp"
#include "io/image_io.hpp"
#include "options.hpp"
#include "outputs.hpp"
#include "pipeline/result_json.hpp"
#include "plan/plan_json.hpp"
#include "shard_files.hpp"

namespace stinr::cli {

double peak_memory_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;  // kilobytes on Linux
}

Json input_checksums(const Flags& o) {
  // A shard reading only its frames: the summary's, and the summary itself (so merge refuses
  // shards run from different summaries).
  const bool shard_of_summary = bool(o.summary_inputs);
  Json inputs = shard_of_summary ? *o.summary_inputs : Json::object();
  for (const auto& [key, path] : {std::pair<const char*, const std::string&>{"psf", o.psf}, {"meas", o.meas}, {"gt", o.gt},
                                  {"dark", o.prep.dark}, {"summary", o.summary}}) {
    if (path.empty() || (shard_of_summary != (std::string(key) == "summary"))) continue;
    char hex[24];
    std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)hash_inputs({path}));
    std::error_code ec;  // the absolute path too: `stinr merge` never writes over an input, from any folder
    const std::string absolute = std::filesystem::absolute(path, ec).lexically_normal().string();
    inputs.set(key, Json::object().set("path", path).set("absolute", ec ? path : absolute).set("fnv1a64", std::string(hex)));
  }
  return inputs;
}

Json given_json(const pipeline::Options& po) {
  Json j = Json::object();
  j.set("method", po.method);
  for (const auto& [name, value] : pipeline::given_options(po)) j.set(name, value);
  return j;
}

Json run_record(const Json& metrics, const pipeline::Options& po, const Flags& o) {
  Json run = metrics;
  Json command = Json::array();
  command.push("stinr");
  for (const std::string& a : original_args()) command.push(a);
  return run.set("command", command).set("options_given", given_json(po)).set("inputs", input_checksums(o));
}

void write_result_files(const std::string& tmp, const pipeline::Result& r, const Video& shown, const FileChoices& f) {
  const bool inr_model = bool(r.inr);
  write_frames(tmp, shown, 16, 1.f);
  // The step the INR's validation kept (one window: its steps are the plot's x).
  const std::optional<int> kept =
      inr_model && r.holdout > 0 && r.batches == 1 ? std::optional<int>(r.inr->held_out_step) : std::nullopt;
  const int warm = inr_model && r.batches == 1 ? r.inr->warm_start_steps : 0;
  write_loss(tmp, r.loss, inr_model ? "loss (mean squared error of a step's frames)" : "objective", kept, warm);
  if (r.plan) write_text(tmp + "/plan.json", plan_json(*r.plan).dump() + "\n");
  if (inr_model) {
    write_trajectories(tmp, *r.inr);
    // To frame 0, one file per frame, or one motion.npy under --save npy (stinr eval reads either).
    if (!r.motion.data.empty() && !f.npy) write_motion(tmp, r.motion);
    if (!r.inr->parameter_values.empty()) write_floats(tmp + "/parameters.f32", r.inr->parameter_values);
  }
  if (f.npy) {
    write_npy_video(tmp + "/recon.npy", r.frames);
    Json sidecar = Json::object();  // what the array holds, beside it
    sidecar.set("array", "recon.npy").set("dtype", "float32").set("layout", "frames x height x width x channels");
    sidecar.set("unit", pipeline::kReconstructionUnit).set("method", r.method).set("solver", r.solver);
    write_text(tmp + "/recon.json", sidecar.dump() + "\n");
    if (!r.motion.data.empty()) write_npy_video(tmp + "/motion.npy", r.motion);
  }
  if (f.video) write_video(tmp, *f.video, r.frames.shape.frames, f.fps);
}

namespace {

// Under --shard: the shard's folder. Its run record is the library's for its windows; merge
// reads it back with the arrays.
void write_shard_result(const pipeline::Result& r, const pipeline::Options& po, const Backend& be, const Flags& o,
                        const Outputs& outs, const Display& display, const Shape& video) {
  ShardFolder s;
  ShardIdentity& id = s.id;
  id.version = version(), id.commit = commit();
  id.inputs = input_checksums(o);
  id.options = given_json(po);
  for (const std::string& a : identity_args(caller_args(original_args()))) id.command.push(a);
  id.count = po.shard.count;
  id.frames = video.frames, id.channels = video.channels, id.height = video.height, id.width = video.width;
  id.window = r.inr->window, id.overlap = r.inr->overlap, id.motion = r.inr->config.motion;
  s.index = po.shard.index;
  s.first = r.inr->parts.front().index, s.end = r.inr->parts.back().index + 1;
  s.ymax = r.measurement_max, s.zero_residual = r.zero_residual;
  s.device = be.device_name();
  Json m = Json::object();
  m.set("made_by", kMadeBy);
  const Json library = pipeline::result_json(r, po);
  for (const auto& [k, v] : library.fields()) m.set(k, v);
  m.set("backend", be.kind_name()).set("device", be.device_name()).set("peak_memory_mib", peak_memory_mib());
  // The frames' display and the files merge writes, as this command line chose them.
  Json files = Json::object();
  files.set("save_npy", bool(o.save)).set("video", o.video ? Json(*o.video) : Json()).set("fps", o.fps.value_or(kVideoFps));
  files.set("display_gamma", display.gamma).set("display_clip", display.clip_percentile);
  m.set("files", files);
  s.record = run_record(m, po, o);
  s.plan = r.plan ? plan_json(*r.plan) : Json();
  s.inr = *r.inr;
  Json marker = Json::object();
  marker.set("made_by", kMadeBy).set("method", po.method).set("shard", o.shard.value_or(""));
  const OutputFolder& out = outs.out;
  publish_folder(out, marker.dump() + "\n", [&](const std::string& tmp) {
    write_shard(tmp, s);
    write_text(tmp + "/run.json", s.record.dump() + "\n");
    write_loss(tmp, r.loss, "loss (mean squared error of a step's frames)");
    if (!r.inr->parameter_values.empty()) write_floats(tmp + "/parameters.f32", r.inr->parameter_values);
  });
  remove_checkpoint(out.path);
  remove_partial_folder(out, kMadeBy);
  std::printf("reconstruct: inr shard %d/%d (windows %d-%d of %zu), %.2f s; wrote %s/ (join the shards with stinr merge)\n",
              s.index, id.count, s.first, s.end - 1, r.inr->spans.size(), r.seconds, out.path.c_str());
}

}  // namespace

void write_result(const pipeline::Result& r, const pipeline::Options& po, const Backend& be, const Flags& o,
                  const Outputs& outs, const Display& display, int frames) {
  // 5. The files. (A result that is no reconstruction was refused by the library: exit 3.)
  if (po.shard.count > 0) {
    write_shard_result(r, po, be, o, outs, display, r.inr->rec.shape);
    return;
  }
  const OutputFolder& out = outs.out;
  const std::string& method = po.method;
  const double per_it = r.seconds / (double(std::max(1, r.iterations)) * std::max(1, r.batches));
  float shown_scale = 1;
  const Video shown = display_frames(r.frames, display, &shown_scale);
  // The library's record of the run (the same keys as Python's .info), then what only the command line knows.
  Json m = Json::object();
  m.set("made_by", kMadeBy);
  const Json record = pipeline::result_json(r, po);
  for (const auto& [k, v] : record.fields()) m.set(k, v);
  m.set("backend", be.kind_name()).set("device", be.device_name());
  m.set("output_scale", double(shown_scale)).set("display_gamma", display.gamma).set("display_clip", display.clip_percentile);
  m.set("peak_memory_mib", peak_memory_mib());
  const Json run = run_record(m, po, o);
  char quality[96] = "";
  if (r.quality) std::snprintf(quality, sizeof quality, ", PSNR %.2f dB, SSIM %.4f", r.quality->psnr_mean, r.quality->ssim_mean);
  Json marker = Json::object();
  marker.set("made_by", kMadeBy).set("method", method).set("psf", o.psf).set("meas", o.meas);
  FileChoices f;
  f.npy = bool(o.save), f.video = o.video, f.fps = o.fps.value_or(kVideoFps), f.display = display;
  // STINR_TEST_PUBLISH_WAIT=FILE (tests only): say so on stderr and wait (at most 120 s) until FILE
  // exists, so a test can change the outputs between the plan and the publish without a race.
  if (const char* wait = std::getenv("STINR_TEST_PUBLISH_WAIT")) {
    std::fprintf(stderr, "stinr: test: waiting for %s before publishing\n", wait);
    std::fflush(stderr);
    std::error_code ec;
    for (int i = 0; i < 2400 && !std::filesystem::exists(wait, ec); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // Checked again before anything is published: it may have appeared during the run.
  if (!o.metrics.empty() && !outs.metrics_inside) recheck_output_file("--metrics-json", o.metrics, kMadeBy, o.force);
  publish_folder(out, marker.dump() + "\n", [&](const std::string& tmp) {
    write_result_files(tmp, r, shown, f);
    write_text(tmp + "/run.json", run.dump() + "\n");
    if (outs.metrics_inside) write_text(tmp + "/" + std::filesystem::path(o.metrics).filename().string(), m.dump() + "\n");
  });
  // The run is complete: its checkpoint and an earlier interrupted rerun's frames are no longer needed.
  if (r.inr || r.tv_time) remove_checkpoint(out.path);  // the INR's or fista-st's
  remove_partial_folder(out, kMadeBy);
  if (!o.metrics.empty() && !outs.metrics_inside) write_text(o.metrics, m.dump() + "\n");
  // Under the plan, --method inr may run a baseline (a still scene, bright data): say which ran.
  const std::string ran = r.solver.empty() || r.solver == method ? method : method + " (the plan ran " + r.solver + ")";
  std::printf("reconstruct: %s, %d frame(s), %.2f s (%.2f ms per iteration)%s; wrote %s/\n", ran.c_str(),
              frames, r.seconds, 1e3 * per_it, quality, out.path.c_str());
}

}  // namespace stinr::cli
