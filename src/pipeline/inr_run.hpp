#pragma once
// The INR over a video: its options resolved into a model, the output scale, windows over long
// videos, the warm start, validation, the divergence guard, checkpoints, the loss history and
// the motion (a dense field and the tracks of material points). No I/O: progress and notes
// go to the Observer.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "core/video.hpp"
#include "inr/inr.hpp"
#include "pipeline/history.hpp"
#include "pipeline/inr_checkpoint.hpp"
#include "pipeline/observer.hpp"
#include "pipeline/options.hpp"
#include "pipeline/windows.hpp"
#include "plan/plan.hpp"
#include "recon/divergence.hpp"

namespace stinr::pipeline {

// The refusals of INR options that their ranges (the option table's, check_option_ranges) do not
// cover: an unknown preset, frames_per_step past the video's `frames`, options that exclude each
// other or need motion, enc_max_freq not a power of 2, unknown precision or output. SettingError
// names the option. check_options calls it before any work, without building a config.
void check_inr_options(const InrOptions& o, int frames);

// The model: `base` (the plan's) or the named preset, with every given option checked
// (check_inr_options) and applied. `frames`: the video's length (frames_per_step <= frames).
InrConfig inr_config(const InrOptions& o, const std::optional<InrConfig>& base, int frames);

// The fast preset's object grid from the noise level (grid_finest of the plan), unless given;
// the options unchanged for another preset. `why`: what was chosen, in words (empty if nothing).
InrOptions with_noise_grid(InrOptions o, const Plan& plan, int frames, std::string* why = nullptr);

// An INR run's settings, every one resolved.
// The motion-TV prior's smoothing in pixels: near-L1 above a tenth of a pixel a frame.
constexpr double kMotionTvEpsPx = 0.1;

struct InrSpec {
  InrConfig config;
  std::string preset = "auto";  // the name, for messages
  int window = 0;               // frames reconstructed jointly (0 = all); longer videos slide
  int overlap = 0;              // frames consecutive windows share (pipeline/windows.hpp), blended
  // The windows to fit, [first_window, end_window) of window_spans (end 0: to the last): a
  // shard. Each window's fit depends on its own frames only, so shards joined by join_windows
  // give the bits of one run over every window.
  int first_window = 0, end_window = 0;
  // The whole video's shape when the measurements are only frames [frame_offset, ...) of it (a
  // shard given a summary); frames 0: the measurements are the video.
  Shape video;
  int frame_offset = 0;
  // Stop a window early when the checked loss's excess over the noise floor has not fallen by
  // plateau_tol (relative) for `patience` steps (0: run every step). noise_floor: the loss a
  // perfect fit leaves, the measurements' noise variance per value (the plan's gain x their
  // mean; 0: unknown, the loss itself is tested).
  int patience = 0;
  double plateau_tol = 0.02, noise_floor = 0;
  // Validation (0: off): hold out this fraction of the measurement values from the loss, keep
  // the parameters where their loss was lowest, and stop a window when it has not fallen for
  // holdout_patience of the schedule.
  double holdout = 0, holdout_patience = 0.25;
  // Warm start: before each window, fit the INR for warm_start_steps steps to these frames
  // directly (an identity forward model: a delta PSF), then train on the measurements from
  // there. Frames of the measurements' shape, in the INR's units (a baseline's estimate).
  // With warm_start_st, warm_start is empty and each window's frames are space-time TV over
  // exactly that window's measurements at these weights (no window reads another's frames, so a
  // shard's windows start as they do in a run over every frame).
  Video warm_start;
  int warm_start_steps = 0;
  std::string warm_start_method = "fista";  // what makes the warm start's frames: fista or fista-st
  std::optional<SpaceTimeWeights> warm_start_st;
  // The motion prior's weight, relative to the noise (InrOptions::motion_prior): run_inr sets
  // InrConfig::motion_l2 from it and noise_floor (0 when either is 0).
  float motion_prior = 0;
  // The motion-TV prior's weight, relative to the noise (InrOptions::motion_tv): run_inr sets
  // InrConfig::motion_tv from it and noise_floor, smoothed by kMotionTvEpsPx.
  float motion_tv = 0;
  // The motion gate's weight, relative to the noise (InrOptions::motion_gate): run_inr sets
  // InrConfig::motion_gate from it and noise_floor.
  float motion_gate = 0;
  Video weights;  // 0/1 per measurement value (DataPair::weights): 0s are out of the loss; empty: all count
  bool history = false;  // record the loss history (about 20 points per window), scored against truth when given
  Video truth;
};

// The windows' length and overlap from the options, else the plan's, else (a named preset) all
// frames and plan_overlap's rule for the model's motion.
struct WindowLayout {
  int window = 0, overlap = 0;
};
WindowLayout window_layout(const InrOptions& o, const Plan* plan, const InrConfig& config, int frames);

// The run from its options. Under the `auto` preset (plan given), the plan's model, window,
// validation and warm start (FISTA-TV frame by frame at the plan's weight) unless an option
// says otherwise; with a named preset, validation and warm start are off unless given (the
// warm start then uses FISTA-TV's default weight), except the fast preset's validation (kHoldout
// of the values held out, on by default). psf, meas and weights as for run_inr. A holdout that
// would leave fewer than kMinHeldOut values out of a window (the last, smallest one) is refused
// when given, and turned off when it is the default: the held-out loss of fewer values is too
// noisy to choose parameters by (its relative spread is about sqrt(2 / count), 14% at 100).
constexpr int kMinHeldOut = 100;
// That rule: `holdout` when a window (of `window` frames, 0: all) keeps at least kMinHeldOut
// values out of the loss; else BadInput when it was `given`, 0 when it is a default. The
// windows overlap by `overlap` (window_spans).
double checked_holdout(double holdout, bool given, int window, int overlap, const Video& meas, const Video& weights);
// `obs` sees the warm start's FISTA-TV loop (its progress, and an interrupt: Error Interrupted,
// nothing to resume before the INR's first step).
// With shard_count > 0, only shard `shard_index`'s windows (shard_windows) are fitted, and only
// their frames are warm-started.
// What a shard needs of the whole video besides its own frames, so that it reads only those
// (summarize): the video's shape, the measurements' maximum, the INR's noise floor and the zero
// image's residual (of the scaled measurements), the saturated values, the plan (auto and fast
// presets), the INR's windows and its validation fraction as checked against the last window.
// Each is the value reconstruct() computes from every frame, with its bits.
struct VideoSummary {
  Shape shape;
  float ymax = 0;
  double noise_floor = 0, zero_residual = 0;
  long saturated = 0;
  double holdout = 0;
  int window = 0, overlap = 0;
  std::optional<Plan> plan;
};

// With `whole` (the video's summary), `meas` and `weights` are exactly the shard's frames, and
// the spec says where they lie.
InrSpec inr_spec(Backend& be, const Video& psf, const Video& meas, const InrOptions& o, const Plan* plan,
               const Video& weights, const Observer& obs = {}, int shard_index = 0, int shard_count = 0,
               const VideoSummary* whole = nullptr);
// The validation fraction before checked_holdout: given, else the plan's, else the fast preset's.
double default_holdout(const InrOptions& o, const Plan* plan);

// The warm start's target: FISTA-TV frame by frame (200 iterations, weight tv, the measurement
// weights), or with `st` space-time TV over windows of `window` frames sharing `overlap` (0: all
// of `meas` as one window, as each INR window's own warm start takes it), clipped at 0. An
// interrupt seen by `obs` is Error(Interrupted).
struct WarmStartSt {
  SpaceTimeWeights weights;
  int window = 0, overlap = 0;
};
Video warm_start_frames(Backend& be, const Video& psf, const Video& meas, float tv, const Video& weights,
                        const Observer& obs = {}, const std::optional<WarmStartSt>& st = std::nullopt);

struct InrResult {
  Video rec;  // the video's frames (a shard's result: only its shape; its windows are in parts)
  double seconds = 0, seconds_per_step = 0, final_loss = 0;  // final_loss: the last batch's mean squared error
  double residual = 0;  // 1/2 ||A x - y||^2 over every frame
  size_t parameters = 0;
  int steps = 0, windows = 0;
  int early_stops = 0;                        // windows that stopped at a loss plateau (or validation)
  int held_out_step = 0;                      // of the last window: the step whose parameters are kept (validation)
  int warm_start_steps = 0;                   // of the last window: its warm start's steps (0: none)
  double ceiling_fraction = 0;                // the largest fraction of a window's values at its output ceiling
  InrConfig config;                           // of the last window
  int rollbacks = 0;                          // divergence-guard rollbacks (each halved the rates)
  std::vector<float> parameter_values;        // of the last window: Motion MLP then Object MLP
  // Each frame's canonical field (inr/motion_field.hpp) from the window it belongs to (owner_motion),
  // frames x 2 x H x W in pixels; each window has its own object coordinates. Zero without a
  // Motion MLP.
  Video motion;
  int window = 0, overlap = 0;
  std::vector<WindowSpan> spans;     // every window of the video
  std::vector<WindowOutput> parts;   // the windows fitted (all of them, or a shard's), in order
  std::vector<LossPoint> history;
};

// rec, motion and residual of a result whose parts are every window: blended, owned, summed.
void join_windows(InrResult& r);

// What a driver around run_inr asks of it: checkpoints (every `checkpoint_every` steps; none:
// every `checkpoint_seconds` of work; 0: never) and a resume state. When the observer's
// interrupt is set, run_inr hands over a checkpoint and throws InrInterrupted with the frames so far.
struct InrHooks {
  std::function<void(InrCheckpoint)> checkpoint;  // takes the checkpoint (inputs_hash for the driver to set)
  std::optional<int> checkpoint_every;  // none: about every checkpoint_seconds of work
  double checkpoint_seconds = 60;
  const InrCheckpoint* resume = nullptr;
  // Called after every `observe_every`-th step of a window (and its last) with the model and the
  // window's first frame: for curves of quality against time (bench tradeoff). Its own time is
  // part of InrResult::seconds; the caller subtracts it.
  std::function<void(int step, Inr& inr, int window_f0)> observe;
  int observe_every = 0;
};

// psf: sum 1 per channel; meas: scaled to a maximum of 1 (as the baselines).
InrResult run_inr(Backend& be, const Video& psf, const Video& meas, const InrSpec& run, const InrHooks& hooks = {},
                  const Observer& observer = {}, const DivergenceGuard& guard = {});

// Thrown by run_inr when interrupted: the frames rendered so far (later windows are 0).
struct InrInterrupted {
  InrResult partial;
  int step = 0, window_f0 = 0;
};

// The tracks of the whole video (stitched_tracks) of a joined result.
Trajectories trajectories(const InrResult& r);

}  // namespace stinr::pipeline
