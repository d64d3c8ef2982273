#pragma once
// The frame-by-frame methods (fista, fista-avg, admm, wiener; the untrained network's run is
// pipeline/udn_run.hpp) over a video: each method's
// units, defaults, batching over frames, the data residual and the loss history. The
// algorithms themselves are in src/recon; this layer does no I/O (progress and notes go to the
// Observer).
#include <optional>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "core/video.hpp"
#include "pipeline/baseline_checkpoint.hpp"
#include "pipeline/history.hpp"
#include "pipeline/observer.hpp"
#include "pipeline/options.hpp"
#include "plan/plan.hpp"
#include "recon/divergence.hpp"

namespace stinr::pipeline {

// FISTA: mu in 1/2||Ax - y||^2 + mu TV(x), PSF summing to 1 per channel, measurements scaled
// to a maximum of 1. reconstruct() takes the plan's rule from the data when no weight is given
// (fista_tv_rule, docs/baselines.md); this fixed weight serves where no data is measured (the
// INR's warm start without a plan, bench recon's step).
constexpr float kDefaultTvFista = 3e-4f;
// ADMM: tau in the tutorial's units (PSF and each measurement frame of unit L2 norm). The
// tutorial's 1e-4 thresholds every gradient to zero on the built-in scenes (tau/mu2 = 10 far
// above |Psi x|, so any tau >= 1e-5 gives the same image). reconstruct() takes the plan's rule
// from the data (admm_tv_fista_units); this fixed tau, the best compromise measured on hydra at
// 50 and 1000 photons (docs/baselines.md), serves where no data is measured.
constexpr float kDefaultTvAdmm = 1e-7f;
// Wiener: lambda in 1/2||Mx - y||^2 + lambda/2||x||^2 with the PSF of unit L2 norm;
// reconstruct() takes wiener_lambda_rule of the data's photons, this where none is measured.
constexpr float kDefaultWienerLambda = 1.f;  // measured on hydra, docs/baselines.md
constexpr int kDefaultIters = 200;

bool is_baseline(const std::string& method);

// 1/2 ||y||^2: the data residual of the zero image.
double zero_residual(const Video& meas);

// fista-st: FISTA's prox warm-starts from the previous iteration's dual (measured in
// docs/baselines.md, "Space-time TV"). The frame-by-frame FISTA keeps its cold start (its bits).
constexpr bool kFistaStProxWarmStart = false;

// A baseline's settings, every one resolved (the options' defaults applied and checked).
struct BaselineSpec {
  std::string method;  // fista | fista-avg | fista-st | admm | wiener
  int iters = kDefaultIters;
  float tv = kDefaultTvFista;
  float mu1 = 1e-6f, mu2 = 1e-5f, mu3 = 4e-5f;  // admm (the DiffuserCam tutorial's defaults)
  float lambda = kDefaultWienerLambda;
  // admm: when set, tau is not `tv` but this FISTA-unit weight converted per batch (the plan's
  // rule, kAdmmRuleFactor x mu / (||h|| ||y||): see plan/plan.hpp).
  std::optional<float> admm_tv_fista_units;
  int window = 0;      // frames per batch (fista, admm, wiener), averaged together (fista-avg) or fitted together (fista-st); 0 = all
  // fista-st: the temporal weight (kTimeConstantMu or more: each window's frames one image, its
  // measurements' mean reconstructed as fista-avg does), the joint or split norm, the frames
  // consecutive windows share (blended as the INR's, pipeline/windows.hpp).
  float tv_time = 1;
  bool tv_time_joint = true;
  std::optional<int> overlap;  // none: plan_overlap for a moving window
  bool prox_warm_start = kFistaStProxWarmStart;
  bool time_constant() const { return tv_time >= float(kTimeConstantMu); }
  float fista_step_scale = 1;  // FISTA's step in units of 1/L (above 1 it may diverge: tests)
  // 0/1 per measurement value (DataPair::weights): FISTA leaves the 0s (saturated pixels) out of
  // its data term; averaged FISTA keeps a pixel of the mean only where every frame is kept.
  // ADMM and Wiener use every value as measured. Empty: all count.
  Video weights;
  // The loss history: recorded where the loss is measured (about 20 points per batch), scored
  // against `truth` when it is given (the measurements' shape).
  bool history = false;
  Video truth;
};

// The options of each method into a spec: BadInput (SettingError) names a value out of range.
BaselineSpec baseline_spec(const std::string& method, const FistaOptions& o);  // fista, fista-avg, fista-st
BaselineSpec baseline_spec(const AdmmOptions& o);
BaselineSpec baseline_spec(const WienerOptions& o);

struct BaselineResult {
  Video rec;              // the measurement's shape, in the unit of A x = y with the PSF at sum 1 per channel
  double residual = 0;    // the data term each method minimises, summed over batches
  double zero_residual = 0;  // the same data term of the zero image (1/2 ||y||^2 in its units)
  int batches = 0;
  int rollbacks = 0;      // divergence-guard rollbacks (FISTA: each halved the step)
  int iterations = 0;     // per batch (1 for the closed-form Wiener filter)
  int overlap = 0;        // frames consecutive windows share (fista-st)
  float tv = 0, lambda = 0;  // the weights used
  double seconds = 0;
  std::vector<LossPoint> history;
};

// A network output's maximum (the INR's and the UDN's sigmoid-shaped activation): 1.5 x the
// 99.9th percentile of a quick FISTA-TV reconstruction of the averaged measurements (50
// iterations), so the object fits the activation's range whatever the data's scale.
float output_scale_estimate(Backend& be, const Video& psf, const Video& meas);

// psf: sum 1 per channel (load_pair); meas: scaled to a maximum of 1.
// Thrown when the observer's interrupt was set: the frames before frames_done are finished; the
// batch from frames_done holds its estimate at `iteration`; later frames are zero.
struct BaselineInterrupted {
  BaselineResult partial;
  int frames_done = 0, iteration = 0;
};

// Divergence (recon/divergence.hpp) is rolled back (FISTA) or stops the run: ErrorKind::Numerics.
// fista-st takes checkpoints and resumes from one (hooks; the others ignore them): a resumed run
// ends with the bits of one never interrupted. BadInput when the resume's state does not fit.
BaselineResult run_baseline(Backend& be, const Video& psf, const Video& meas, const BaselineSpec& spec,
                            const Observer& observer = {}, const DivergenceGuard& guard = {}, const BaselineHooks& hooks = {});

}  // namespace stinr::pipeline
