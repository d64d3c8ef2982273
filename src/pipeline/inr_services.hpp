#pragma once
// The services run_inr composes around its window loop (pipeline/inr_run.cpp), each a part with
// one job: the priors' weights in the INR's units, the memory budget, the held-out values, the
// warm start, the plateau and validation stops, the checkpoint clock, a window's data term and
// its motion field. No I/O: notes go to the Observer.
#include <chrono>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "core/video.hpp"
#include "inr/inr.hpp"
#include "pipeline/checkpoint_clock.hpp"
#include "pipeline/inr_run.hpp"
#include "pipeline/observer.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/divergence.hpp"

namespace stinr::pipeline {

// The spec's motion priors (weights relative to the noise, pixels) as the INR's weights (its
// coordinates span 2 across the frame, the loss is per measurement value).
InrConfig with_noise_priors(InrConfig cfg, const InrSpec& spec, const Shape& s);

// The memory budget, before anything is allocated: frame by frame when the batched step does not
// fit, else Error OutOfResources saying what would fit (a smaller preset, more downsampling).
void fit_memory_budget(Backend& be, const Shape& window, const std::string& preset, InrConfig& cfg, const Observer& obs);

// Validation's held-out values of a window: a seeded `fraction` of the values in the loss,
// taken out of `w` (made all ones when empty) and returned as a 0/1 mask (empty when fraction 0).
Video hold_out(Video& w, const Shape& y, double fraction, uint64_t seed, int f0);

// The warm start of frames [f0, f0 + n): the INR fitted for `steps` steps to `target` (FISTA-TV's
// frames) through a delta PSF, with the drive loop and guard of the run, its output ceiling
// widened (in cfg) until the fit stays below it. Returns the parameters to start from. An
// interrupt is Error(Interrupted): nothing of the window to keep.
std::vector<float> warm_start_fit(Backend& be, InrConfig& cfg, const Video& target, int steps, int f0, bool resumed_run,
                                  const DivergenceGuard& guard, const Observer& obs);

// The plateau stop: the step at which the checked loss's excess over the noise floor last fell by
// `tol` (relative); stop when `patience` steps pass without that (0: never).
struct PlateauStop {
  double best = std::numeric_limits<double>::infinity();
  int step = 0;
  bool test(int it, double loss, double noise_floor, double tol, int patience, bool done) {
    const double excess = std::max(loss - noise_floor, 0.0);  // what the model can still remove
    if (excess < best * (1 - tol)) best = excess, step = it;
    return patience > 0 && it - step >= patience && !done;
  }
};

// Validation: the lowest held-out loss so far, its step and the parameters there; stop when it
// has not fallen for `patience` steps.
struct ValidationStop {
  double best = std::numeric_limits<double>::infinity();
  int step = 0;
  std::vector<float> params;
  double last = std::numeric_limits<double>::quiet_NaN();  // the held-out loss at the last test
  bool test(Inr& inr, int it, int patience, bool done) {
    const double loss = inr.holdout_loss();
    last = loss;
    if (loss < best) best = loss, step = it, params = inr.rendered_values();
    return it - step >= std::max(1, patience) && !done;
  }
};


// A window's data term 1/2 ||A x - y||^2 of rendered frames over the values in the loss (w != 0,
// or all), as the baselines report it.
class WindowResidual {
 public:
  WindowResidual(Backend& be, const Video& psf, const Video& y, const Video& w) : be_(be), A_(be, psf, y.shape.frames), y_(y), w_(w) {}
  double operator()(const Video& x);
  std::vector<double> per_frame(const Video& x);  // the same, frame by frame

 private:
  Backend& be_;
  DiffuserModel A_;
  const Video& y_;
  const Video& w_;
};

// The Motion MLP's field at every pixel centre of frames [f0, f0 + n), in pixels (canonical:
// inr/motion_field.hpp), into motion (frames x 2 x H x W).
void window_motion(Inr& inr, int f0, int n, Video& motion);

}  // namespace stinr::pipeline
