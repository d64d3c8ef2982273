#pragma once
// The INR for the commands that run it (reconstruct, demo): options, the output scale,
// windows over long videos, progress, and the motion trajectories (CSV and picture).
#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "backend/backend.hpp"
#include "core/video.hpp"
#include "checkpoint.hpp"
#include "inr/inr.hpp"
#include "plan/plan.hpp"
#include "recon/divergence.hpp"

namespace stinr::cli {

// The INR's settings as the commands take them: each absent (the preset's) or given.
struct InrSpec {
  std::string preset = "auto";   // auto: the plan's model (src/plan), given as `base`
  std::optional<InrConfig> base;  // the model to start from instead of a named preset (the plan's)
  std::optional<bool> motion;     // override: a Motion MLP or none
  std::optional<int> iters, frames_per_step;
  std::optional<int> enc_max_freq;  // cycles across the image at the highest level, a power of 2
  std::optional<int> t_levels, motion_xy_levels;
  std::optional<float> lr_object, lr_motion, lr_decay, ema, coarse_to_fine;
  std::optional<std::string> output;  // sigmoid | relu | squareplus
  int window = 0;                     // frames reconstructed jointly (0 = all); longer videos slide
  // Stop a window early when the checked loss's excess over the noise floor has not fallen by
  // plateau_tol (relative) for `patience` steps (0: run every step). noise_floor: the loss a
  // perfect fit leaves, the measurements' noise variance per value (the plan's gain x their
  // mean; 0: unknown, the loss itself is tested).
  int patience = 0;
  // Validation (0: off): hold out this fraction of the measurement values from the loss, keep
  // the parameters where their loss was lowest, and stop a window when it has not fallen for
  // holdout_patience of the schedule.
  double holdout = 0;
  double holdout_patience = 0.25;
  double plateau_tol = 0.02;
  double noise_floor = 0;
  uint64_t seed = 1;
  bool progress = true;
  // Warm start: before each window, fit the INR for warm_start_steps steps to these frames
  // directly (an identity forward model: a delta PSF), then train on the measurements from
  // there. Frames of the measurements' shape, in the INR's units (a baseline's estimate).
  Video warm_start;
  int warm_start_steps = 0;
  Video weights;  // 0/1 per measurement value (DataPair::weights): 0s are out of the loss; empty: all count
};


// The preset with every given setting checked and applied: BadInput names the option, the
// value and the accepted range. `frames`: the video's length (frames_per_step <= frames).
InrConfig resolve_inr_config(const InrSpec& spec, int frames);

struct InrResult {
  Video rec;
  double seconds = 0, seconds_per_step = 0, final_loss = 0;  // final_loss: the last batch's mean squared error
  double residual = 0;  // 1/2 ||A x - y||^2 over every frame
  size_t parameters = 0;
  int steps = 0, windows = 0;
  int early_stops = 0;                        // windows that stopped at a loss plateau (or validation)
  int held_out_step = 0;                      // of the last window: the step whose parameters are kept (validation)
  InrConfig config;                           // of the last window
  int rollbacks = 0;                          // divergence-guard rollbacks (each halved the rates)
  std::vector<float> parameter_values;        // of the last window: Motion MLP then Object MLP
  // The Motion MLP's canonical field (inr/motion_field.hpp), frames x 2 x H x W in pixels; each
  // window of `window` frames has its own object coordinates. Zero without a Motion MLP.
  Video motion;
  int window = 0;
};

// psf: sum 1 per channel; meas: scaled to a maximum of 1 (as the baselines).
// What the driver around run_inr asks of it: checkpoints (every `checkpoint_every` steps; < 0:
// every `checkpoint_seconds` of work; 0: never), a resume state, and an interrupt flag (set
// by a signal handler): when it is set, run_inr writes a checkpoint and throws InrInterrupted
// with the frames so far.
struct InrHooks {
  std::function<void(InrCheckpoint)> checkpoint;  // takes the checkpoint (inputs_hash for the driver to set)
  int checkpoint_every = -1;
  double checkpoint_seconds = 60;
  const InrCheckpoint* resume = nullptr;
  const std::atomic<bool>* interrupt = nullptr;
  // Called after every `observe_every`-th step of a window (and its last) with the model and the
  // window's first frame: for curves of quality against time (bench tradeoff). Its own time is
  // part of InrResult::seconds; the caller subtracts it.
  std::function<void(int step, Inr& inr, int window_f0)> observe;
  int observe_every = 0;
};

// The plan's INR into spec: the model, the window, validation; and the warm start's target,
// FISTA-TV frame by frame at the plan's weight (steps 0: none). Options given by the user win:
// pass them through `holdout` and `warm_start_steps` when given.
void apply_plan(Backend& be, const Video& psf, const Video& meas, const Plan& plan, std::optional<double> holdout,
                std::optional<int> warm_start_steps, InrSpec& spec);
// The warm start's target: FISTA-TV frame by frame (200 iterations, weight tv, the measurement
// weights), clipped at 0.
Video warm_start_frames(Backend& be, const Video& psf, const Video& meas, float tv, const Video& weights);

InrResult run_inr(Backend& be, const Video& psf, const Video& meas, const InrSpec& spec, const InrHooks& hooks = {},
                  const DivergenceGuard& guard = {});

// Thrown by run_inr when interrupted: the frames rendered so far (later windows are 0).
struct InrInterrupted {
  InrResult partial;
  int step = 0, window_f0 = 0;
};

// Tracks of material points through each window (inr/motion_field.hpp's track_points): points
// on a grid of about 16 per side, started in the window's first frame. on_object (per window,
// per point) marks the points where that frame is brighter than kOnObject of its maximum.
constexpr float kOnObject = 0.25f;
struct Trajectories {
  std::vector<float> start;                   // (x, y) pixels per point, in each window's first frame
  std::vector<std::vector<float>> positions;  // per frame: (x, y) per point
  std::vector<bool> on_object;                // windows x points
};
Trajectories trajectories(const InrResult& r);

// trajectories.csv (point, window, frame, x, y, dx, dy in pixels from the window's first frame,
// on_object) and trajectories.png: the paths of the points on the object, coloured by time
// (blue first, yellow last), over the first frame in grey and the last in magenta.
void write_trajectories(const std::string& dir, const InrResult& r);

}  // namespace stinr::cli
