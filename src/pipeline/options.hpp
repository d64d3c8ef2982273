#pragma once
// The settings of each method, as a caller gives them: every field absent (the method's
// default, or the plan's under the INR's `auto` preset) or a value, checked by the method
// (core/settings.hpp: SettingError names the field). The field names are the Python module's
// keyword arguments and, with '-' for '_', the command line's flags.
#include <cstdint>
#include <optional>
#include <string>

namespace stinr::pipeline {

// fista (frame by frame), fista-avg (one image from the mean of `window` frames) and fista-st
// (the frames of each window jointly, with space-time TV).
struct FistaOptions {
  std::optional<int> iters;         // default 200
  // mu in 1/2||Ax - y||^2 + mu TV(x) (units: reconstruct.hpp); default fista_tv_rule of the data
  // (fista-st: its own rule, fista_st_rule, with the held-out choice around it)
  std::optional<float> tv;
  std::optional<int> window;        // frames per batch (fista-avg: averaged together; fista-st: fitted together); 0 or absent: all
  std::optional<float> step_scale;  // FISTA's step in units of 1/L, (0, 4]; default 1 (above 1 it may diverge)
  // fista-st: the temporal weight mu_t of space-time TV (a change over one frame costs what one
  // over mu_t pixels does; at kTimeConstantMu or above, the window's frames are one image: the
  // limit, averaged FISTA-TV over the window); default: fista_st_rule of the data's motion.
  std::optional<float> tv_time;
  std::optional<std::string> tv_time_norm;  // fista-st: joint (one norm over dy, dx, mu_t dt; default) | split
  std::optional<int> overlap;       // fista-st: frames consecutive windows share, blended (default: plan_overlap)
  // fista-st without tv: heldout (the rule's weight refined by the held-out choice; default) | rule (the rule's alone)
  std::optional<std::string> tv_choice;
};

struct AdmmOptions {
  std::optional<int> iters;              // default 200
  std::optional<float> tv;               // the DiffuserCam tutorial's tau; default kDefaultTvAdmm
  std::optional<float> mu1, mu2, mu3;    // penalties of v = Mx, u = Psi x, w = x (the tutorial's 1e-6, 1e-5, 4e-5)
  std::optional<int> window;
};

struct WienerOptions {
  std::optional<float> lambda;  // in 1/2||Mx - y||^2 + lambda/2||x||^2; default kDefaultWienerLambda
  std::optional<int> window;
};

// udn: the untrained network, frame by frame (src/udn).
struct UdnOptions {
  std::optional<std::string> preset;  // udn-small (default) | udn-paper
  std::optional<int> iters;           // Adam steps per frame (the preset's: 1000, 2000)
  std::optional<float> lr;            // Adam's learning rate (the preset's: 1e-2, 1e-3)
  std::optional<bool> warm_start;     // start each frame from the previous frame's weights (off)
  std::optional<uint64_t> seed;       // weights and input (default 1)
  std::optional<bool> noise_stop;     // stop a frame at the noise floor (off)
};

struct InrOptions {
  std::optional<std::string> preset;  // auto (default: the plan's model) | fast | tiny | small | medium | paper
  std::optional<bool> motion;         // a Motion MLP or one object for every frame (auto: forces the INR)
  std::optional<int> iters, frames_per_step;
  std::optional<int> enc_max_freq;    // cycles across the image at the highest level, a power of 2
  std::optional<int> t_levels, motion_xy_levels;
  // Hash-grid encodings (GridConfig) in place of the sinusoidal ones, by their finest level's
  // cells a side (0: sinusoidal). The fast preset's object grid: from the plan's noise level.
  std::optional<int> object_grid, motion_grid;
  std::optional<float> lr_grid;
  std::optional<float> lr_object, lr_motion, lr_decay, ema, coarse_to_fine;
  std::optional<std::string> output;  // sigmoid | relu | squareplus
  std::optional<std::string> precision;  // fp32 (default) | fp16: InrConfig::half_storage
  std::optional<int> window;          // frames reconstructed jointly (0: all); longer videos slide
  std::optional<int> overlap;         // frames consecutive windows share, blended (default: plan_overlap)
  std::optional<int> patience;        // stop a window at a loss plateau of this many steps (0: never, the default)
  std::optional<double> holdout;      // validation fraction, [0, 0.5] (auto: the plan's 0.1; presets: 0)
  std::optional<int> warm_start;      // steps fitted to FISTA-TV's frames first (auto: the plan's 500; presets: 0)
  // The warm start's frames: fista (FISTA-TV frame by frame) | fista-st (space-time TV over the
  // INR's windows, at the plan's weights: needs the plan) (auto: the plan's choice; presets: fista).
  std::optional<std::string> warm_start_method;
  std::optional<uint64_t> seed;       // initialisation, frame order, held-out set (default 1)
  // The object prior: FISTA-TV's weight mu on every rendered frame (tv: absolute, in FISTA's
  // units; tv_factor: times the plan's frame-by-frame weight). Off unless given or planned.
  std::optional<float> tv, tv_factor;
  // The motion prior: mean |(dx, dy)|^2 in pixels, weighted by motion_prior x the noise
  // variance of a measurement value / channels (a Gaussian prior of standard deviation
  // 1 / sqrt(motion_prior) pixels); needs the plan's noise estimate (refused with a named
  // preset). Off unless given or planned.
  std::optional<float> motion_prior;
  // The motion-TV prior: the mean over a step's points of |x'_{f+1} - x'_f| in pixels between
  // its consecutive frames (smoothed by 0.1 px), weighted by motion_tv x the noise variance of a
  // measurement value / channels: still parts pay for any movement, moving ones their speed.
  // Needs the plan's noise estimate (refused with a named preset). Off unless given or planned.
  std::optional<float> motion_tv;
  // A static/dynamic split: the displacement gated per pixel and axis by g in (0, 1), the loss
  // gaining motion_gate x the noise variance of a measurement value / channels x the mean gate,
  // so a part moves only where the data pay for it. Needs the plan's noise estimate; not with
  // motion_tv. Off unless given or planned.
  std::optional<float> motion_gate;
};

}  // namespace stinr::pipeline
