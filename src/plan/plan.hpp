#pragma once
// The scene model a video needs, chosen from the measurements themselves (`stinr plan`,
// `reconstruct --preset auto`): no I/O, a pure function of the data, with the evidence for
// every choice in words.
//
// Noise: a DiffuserCam frame is Poisson photon counts times an unknown gain g, so its variance
// is g times its mean. Two estimates of g, each the true gain plus what the signal adds:
//   spatial   the finest Haar diagonal detail of 2x2 blocks, (a - b - c + d) / 2, whose square
//             has mean g * mean(block) for noise alone;
//   temporal  the difference of consecutive frames, whose square has mean 2 g * mean.
// Each is a median over bright blocks of detail^2 / (g-free expectation), divided by the median
// of chi-square with one degree of freedom (0.4549); signal only raises either, so the smaller
// is the estimate. Photons per frame = the brightest mean (99.9th percentile) / g.
// Motion: the energy of the difference between the mean of the first third of the frames and
// that of the last third, against what their noise alone gives, estimated from the spread of
// the frames inside each third (the noise model's 2 g mean when a third is one frame); a scene
// is moving when that ratio, or the consecutive-frame one, is kMotionZ of its standard
// deviations above 1.
#include <string>
#include <vector>

#include "core/video.hpp"
#include "inr/inr.hpp"

namespace stinr {

struct NoiseStats {
  double gain = 0;             // data units per photon (the smaller estimate)
  double gain_spatial = 0, gain_temporal = 0;  // 0 when not available (one frame)
  double photons = 0;          // photons at the brightest pixel of a frame
  double pair_ratio = 0;       // consecutive-frame change / the spatial noise estimate (1: static)
  double motion_ratio = 0;     // first-vs-last-third difference energy / the noise's (1: static); 0 for one frame
  // The ratios in standard deviations of their own spread under no motion (z-scores: about
  // N(0, 1) for a still scene), from the number of values they sum (an effective count that
  // weighs values by their noise variance, the mean under the Poisson model) and the degrees of
  // freedom of each estimate. 0 for one frame.
  double motion_z = 0, pair_z = 0;
};

// `meas`: frames x channels x H x W in any units (linear in photons, background removed).
NoiseStats measure_noise(const Video& meas);

// Motion is a thirds ratio (slow drift) or a consecutive-frame ratio (fast or oscillating
// motion, which averages out over a third) more than kMotionZ of its own standard deviations
// above 1 (NoiseStats::motion_z, pair_z): a false alarm about once in 700 still videos if the
// ratios are Gaussian. Chosen on the scene benchmark's tuning split (docs/quality.md): its 12
// still scenes read |z| <= 2.6 at 10-1000 photons, every drifting, turning, growing and crossing
// scene 3.0 or more. The fixed ratios of the last release (thirds 1.3, pair 1.05) missed three
// of those 30 at 10-50 photons (z 3.0-5.6: a larger PSF spreads a change over more pixels).
constexpr double kMotionZ = 3.0;

// Photons at a frame's brightest pixel above which each frame alone resolves the scene: the plan
// then reconstructs frame by frame (FISTA-TV): on the built-in scenes the INR led FISTA-TV at
// 10-50 photons and trailed it on all three moving scenes at 200 and 1000 (docs/inr.md).
constexpr double kFramePhotons = 100;
// FISTA-TV's weight for the plan's frame-by-frame and averaged solvers, before the held-out
// choice around it (pipeline/tv_choice.hpp): kTvScale x photons^-kTvPower, photons per frame
// (frame by frame) or per frame x frames (the mean). Fitted on the scene benchmark's tuning
// split (docs/quality.md) to the best weight on the truth of its 72 cases frame by frame and its
// 12 still ones averaged: 0.026 x p^-0.685 by least squares in log10, 0.28 decades rms, and this
// rounding fits as well. The last release's 0.017 x p^-0.75 (fitted on the built-in scenes) lay
// 0.33 decades below the tuning split's best on average.
constexpr double kTvScale = 0.024, kTvPower = 0.67;
// kTvScale x photons^-kTvPower, clamped to [1e-6, 0.1]: FISTA-TV's weight for an image of
// `photons` at its brightest pixel (the plan's, and plain --method fista's default).
float fista_tv_rule(double photons);
// ADMM's default tau: FISTA's rule for the same photons converted into ADMM's units (the PSF and
// each batch's frames of unit L2 norm, from FISTA's PSF at sum 1 and measurements at a maximum
// of 1: tau = mu / (||h|| ||y||), pipeline/baselines.cpp) and scaled by kAdmmRuleFactor, the
// median ratio of the best tau on the truth to that conversion; the ratio does not move with
// the photons (3.1e-4 to 3.7e-4 from 10 to 1000: ADMM's 200 iterations at the tutorial's
// penalties want far less than the objective FISTA minimises; docs/baselines.md). Wiener's
// default lambda: kWienerScale x photons^-kWienerPower, clamped to [1e-4, 1e4]; both fitted on
// the scene benchmark's tuning split.
constexpr double kAdmmRuleFactor = 3.5e-4;
constexpr double kWienerScale = 55, kWienerPower = 0.44;
float wiener_lambda_rule(double photons);
// Space-time TV (--method fista-st): lambda sum over pixels and frames of sqrt(dy^2 + dx^2 +
// (mu_t dt)^2), lambda in FISTA's units. At a temporal weight of kTimeConstantMu or more the
// window's frames are solved as their limit, one image for all of them (averaged FISTA-TV over
// the window): a change of the whole range over one frame would cost what an edge of it across
// kTimeConstantMu pixels does, more than any frame of a window gains from it.
constexpr double kTimeConstantMu = 100;
struct SpaceTimeWeights {
  float tv = 0;       // lambda
  float tv_time = 0;  // mu_t (kTimeConstantMu: the time-constant limit)
};
// The rule (docs/baselines.md, "Space-time TV": fitted to the best weights on the truth of the
// scene benchmark's tuning split): where the plan's motion test sees motion, mu_t =
// kStMuMoving and lambda = kStTvFactor x FISTA's rule for one frame's photons; where it sees
// none, mu_t = kStMuStill (a change over a frame costs what one over 16 pixels does: close to
// averaging, which it beat on the tuning split's still and undetected thin motion alike) and
// lambda = FISTA's rule for the photons of every frame together, averaging's weight.
// Frames bright enough to resolve alone (kFramePhotons or more) lean on the data more: there,
// mu_t = kStMuBright.
constexpr double kStMuMoving = 0.5, kStMuBright = 0.125, kStMuStill = 16;
constexpr double kStTvFactor = 0.77;
SpaceTimeWeights fista_st_rule(const NoiseStats& noise, int frames);

// The INR's warm start and TV prior keep the rule they were tuned with (docs/inr.md).
constexpr double kInrTvScale = 0.017, kInrTvPower = 0.75;
// The INR's fitting (docs/inr.md, "Warm start and validation").
constexpr int kWarmStartSteps = 500;
constexpr double kHoldout = 0.1;
// The INR's motion prior (InrOptions::motion_prior): a Gaussian of 1 / sqrt(kMotionPrior) = 100
// pixels on the displacement, weighed against the noise. Where the data pins the motion it
// hardly moves it; where they cannot (a dim or flat still background) it keeps the field at
// rest instead of letting it follow the moving object. Chosen on the scene benchmark's tuning
// split (docs/inr.md, "Priors and schedules tried"): 1e-4 against none and 1e-3.
constexpr float kMotionPrior = 1e-4f;

// Frames consecutive INR windows share, blended across (pipeline/windows.hpp): none when one
// window holds every frame; with motion, kOverlapFraction of a window (at least 2): each window
// has its own object and motion, and the seam between two is where they disagree, so the blend
// runs over a stretch of frames long against the motion between two; a still object per window
// (no Motion MLP) differs between windows only by noise, and 2 frames blend it. At most half a
// window. Measured in docs/inr.md, "Long videos: overlapping windows".
constexpr double kOverlapFraction = 0.2;
int plan_overlap(int frames, int window, bool motion);

struct Plan {
  // What reconstructs the video: "inr" (moving, noisy: the space-time INR), "fista-st" (the
  // frames of each window jointly, space-time TV), "fista-avg" (static:
  // one object, FISTA-TV on the mean of every frame), "fista" (moving, bright: frame by frame).
  std::string solver = "inr";
  // FISTA-TV's weight for the "fista" and "fista-avg" solvers, from the photons each
  // reconstruction sees (kTvScale * photons^-kTvPower), the centre of the held-out choice.
  float tv = 3e-4f;
  bool motion = true;
  int channels = 1;
  int window = 1;              // frames reconstructed together
  int overlap = 0;             // frames consecutive windows share (plan_overlap)
  int enc_max_freq = 4;        // cycles across the image at the highest level
  int object_depth = 4, object_width = 64;
  int motion_depth = 2, motion_width = 32;  // unused when !motion
  int max_steps = 1000;        // the schedule's length (--patience can stop it earlier)
  // How the INR is fitted (measured on three scenes at 10 and 50 photons, docs/inr.md): first
  // warm_start_steps steps towards FISTA-TV's frames (at weight tv), then the measurements with
  // `holdout` of their values held out for validation (the parameters at the lowest held-out
  // loss are kept).
  int warm_start_steps = 0;
  float warm_start_tv = 3e-4f;  // frame by frame: the weight for the photons of one frame
  // The warm start's frames: "fista" (FISTA-TV frame by frame at warm_start_tv) or "fista-st"
  // (space-time TV over the INR's windows at `st`'s weights).
  std::string warm_start_solver = "fista";
  SpaceTimeWeights st;          // fista_st_rule of the whole video: the fista-st solver's and its warm start's
  float tv_frame = 3e-4f;       // the same rule's weight for one frame's photons (tv_factor scales it)
  float inr_tv = 0;             // the INR's TV prior on its rendered frames (InrConfig::tv)
  float motion_prior = 0;       // the INR's motion prior (InrOptions::motion_prior)
  float motion_tv = 0;          // the INR's motion-TV prior (InrOptions::motion_tv)
  float motion_gate = 0;        // the INR's motion gate (InrOptions::motion_gate)
  double holdout = 0;
  int frames_per_step = 2;
  NoiseStats noise;
  long saturated = 0;          // measurement values left out of the loss (DataPair::saturated)
  std::vector<std::string> reasons;      // why, for what will run (the INR's model only where it runs)
  std::vector<std::string> inr_reasons;  // the INR's model and schedule, for a run that asks for it (--motion)
};

// What the INR cannot run (frames above kInrMaxPixels or below kInrMinSide a side): BadInput with
// what would fit, before any work (the plan where it picks the INR, and every INR run).
void check_inr_fits(const Shape& video);

// The plan for these measurements (frames x channels x H x W). BadInput, with the reason and what
// would fit, when the solver it needs cannot run on them (check_inr_fits).
// saturated: how many values were clipped by the sensor (DataPair::saturated), for the record.
// Frames below kPlanMinSide a side (the baselines it may pick run on any size above it), or a
// saturated count outside [0, values], are refused (BadInput).
constexpr int kPlanMinSide = 4;  // 4 of the noise estimate's 2x2 blocks a frame, where a 2x2 frame has 1
Plan make_plan(const Video& meas, long saturated = 0);

// The fast preset's object grid: the finest level's cells a side, kGridCellsPerCycle per cycle of
// the plan's highest frequency (enc_max_freq, which follows the photons per object): a cell a
// quarter of the finest period the noise resolves (measured: docs/inr.md, "The fast preset").
constexpr int kGridCellsPerCycle = 4;
int grid_finest(const Plan& p);

// The INR configuration of a plan (the `small` preset's rates and schedules otherwise).
InrConfig plan_config(const Plan& p);

}  // namespace stinr
