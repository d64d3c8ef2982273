#pragma once
// One call reconstructs a video with any method: stinr's library API under the command line,
// the tests and the Python module.
//
//   Result r = pipeline::reconstruct(backend, psf, meas, options, observer);
//
// psf: one frame, 1 channel or as many as meas, any normalisation (scaled here to sum 1 per
// channel). meas: frames x channels x H x W as measured, background already removed (any
// scale: divided here by its maximum, so every method sees a maximum of 1). The methods:
//   fista      FISTA with isotropic TV, frame by frame (options.fista)
//   fista-avg  FISTA-TV on the mean of `window` frames, one image for them (options.fista)
//   admm       ADMM with anisotropic TV and non-negativity (Antipa et al. 2018; options.admm)
//   wiener     the closed-form Wiener filter (options.wiener)
//   udn        the untrained network (deep image prior), frame by frame (options.udn)
//   inr        the space-time INR (options.inr); its `auto` preset (the default) plans the
//              model from the data (src/plan) and may choose fista or fista-avg instead
//              (Result::solver says which ran; options.inr.motion forces the INR).
// Errors: BadInput (SettingError naming a setting) before any work; Numerics when the result
// is no reconstruction (non-finite, constant, no better than the zero image); an interrupt
// through the observer throws BaselineInterrupted or InrInterrupted with the partial result.
#include <optional>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "core/metrics.hpp"
#include "core/video.hpp"
#include "inr/motion_field.hpp"
#include "pipeline/baselines.hpp"
#include "pipeline/history.hpp"
#include "pipeline/inr_run.hpp"
#include "pipeline/observer.hpp"
#include "pipeline/options.hpp"
#include "pipeline/udn_run.hpp"
#include "plan/plan.hpp"

namespace stinr::pipeline {

// The methods reconstruct() takes, in the order the help lists them.
const std::vector<std::string>& methods();

// The unit of every method's result (Result::frames, recon.npy, Python's arrays), as the run
// records say it.
constexpr const char* kReconstructionUnit =
    "the scene's intensity x such that A x matches the measurements as given (background removed), with the PSF "
    "scaled to sum 1 per channel";

struct Options {
  std::string method = "inr";
  FistaOptions fista;
  AdmmOptions admm;
  WienerOptions wiener;
  UdnOptions udn;
  InrOptions inr;
  // 0/1 per measurement value (0: saturated, left out of FISTA's and the INR's loss); empty: all count.
  Video weights;
  Video truth;         // optional, the measurements' shape: quality in the result, the history scored
  Video truth_motion;  // optional, frames x 2 x H x W (simulate's gt/motion): the motion's endpoint error
  bool history = true; // record the loss history
  // The INR's windows in `shard.count` contiguous blocks (shard_windows), only block
  // `shard.index` fitted (count 0: every window): Result::inr then holds that shard's windows,
  // unjoined, and Result::frames is empty; join_shards joins every shard's into the run over the
  // whole video, with its bits. Only the INR is sharded.
  struct Shard {
    int index = 0, count = 0;
  } shard;
  // With a shard: the whole video's summary (summarize), and the measurements given are only
  // the frames the shard's windows cover (shard_frames); the result has the bits of a shard
  // given every frame.
  const VideoSummary* summary = nullptr;
  InrHooks inr_hooks;  // checkpoints and resume (the command line's)
  BaselineHooks baseline_hooks;  // fista-st's checkpoints and resume (the other frame-by-frame methods keep none)
};

struct Result {
  std::string method;  // as asked
  std::string solver;  // what ran: the method, or under the INR's auto preset the plan's choice
  // The reconstruction, frames x channels x H x W, not clipped, in one unit for every method
  // (kReconstructionUnit): the scene's intensity x such that A x matches the measurements as
  // given, with the PSF scaled to sum 1 per channel (values may be negative for admm and wiener).
  Video frames;
  // The INR's motion: reference fields (inr/motion_field.hpp) to frame 0 of the whole video,
  // chained through the windows (pipeline/windows.hpp), frames x 2 x H x W, pixels (dx then dy).
  // Empty without a Motion MLP.
  Video motion;
  float output_scale = 1;       // 1 / the largest value: what maps the frames to full scale
  float measurement_scale = 1;  // what the measurements were multiplied by (1 / their maximum)
  float measurement_max = 1;    // their maximum (join_shards scales the joined frames by it)
  double seconds = 0;
  double residual = 0, zero_residual = 0;  // the data term, and the zero image's (the method's units)
  int iterations = 0, batches = 0, rollbacks = 0;
  int window = 0;  // frames per batch or window
  long saturated = 0;
  float tv = 0, lambda = 0, mu1 = 0, mu2 = 0, mu3 = 0;  // the weights used (by the methods they apply to)
  // fista-st: its temporal weight (kTimeConstantMu or more: the time-constant limit), norm and
  // the frames its windows share.
  std::optional<float> tv_time;
  bool tv_time_joint = true;
  int overlap = 0;
  std::vector<LossPoint> loss;
  std::optional<Plan> plan;           // under the INR's auto preset
  std::optional<InrResult> inr;       // when the INR ran: its model, steps, tracks
  std::optional<UdnConfig> udn;       // when the UDN ran: its network and optimiser
  double noise_floor = 0, holdout = 0;  // the INR's, as run
  std::optional<VideoMetrics> quality;           // against options.truth
  std::optional<ObjectMotionError> motion_error; // against options.truth_motion
};

// The options checked without the data (every SettingError a run would raise for them), so a
// caller can refuse them before reading files. frames: the video's length when known (0: not yet).
void check_options(const Options& o, int frames = 0);

Result reconstruct(Backend& be, const Video& psf, const Video& meas, const Options& o, const Observer& observer = {});

// The INR's windows over these measurements as reconstruct() would fit them (the plan's, or the
// options'), without fitting: the refusals a sharded run would give (the plan choosing another
// solver, more shards than windows) before any work. For `reconstruct --check-only`.
std::vector<WindowSpan> inr_windows(const Video& meas, const Options& o, long saturated = 0);

// The summary of these measurements (every frame) for a run with these options: BadInput /
// SettingError as the run would give (the plan choosing another solver under a shard, ...).
VideoSummary summarize(const Video& meas, const Options& o, long saturated = 0);
// The frames [first, end) that shard `index` of `count` reads, from a summary.
WindowRange shard_frames(const VideoSummary& v, int index, int count);

// A sharded run's parts joined: every shard's Result::inr (each of the same video, options
// and plan; in shard order), their windows blended, the motion chained to frame 0 and the
// tracks stitched, exactly as one run over every window. `ymax`: the measurements' scale
// (1 / Result::measurement_scale of any shard); zero_residual: the whole video's (any shard's).
// BadInput, naming the window, when the windows are not all there exactly once.
Result join_shards(std::vector<InrResult> shards, const Shape& video, float ymax, double zero_residual);

}  // namespace stinr::pipeline
