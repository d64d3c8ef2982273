#pragma once
// FISTA-TV's weight chosen from the data by validation, for the plan's frame-by-frame and
// averaged solvers: a seeded fraction of the sensor pixels is held out of the data term (the
// same pixels in every frame, so the mean of the frames holds them out too), FISTA-TV runs at
// each candidate weight on the rest, and the weight whose reconstruction predicts the held-out
// values best through the forward model wins. Each sensor value's noise is independent of the
// others', so fitting noise in the kept values does not predict the held-out ones, and
// smoothing away real detail does not either. No I/O.
#include <memory>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "core/video.hpp"
#include "pipeline/baselines.hpp"
#include "pipeline/observer.hpp"
#include "recon/diffuser_model.hpp"

namespace stinr::pipeline {

struct TvChoice {
  float tv = 0;                       // the chosen weight (refine_tv_choice: between candidates)
  float best_candidate = 0;           // the candidate whose held-out error was lowest
  std::vector<float> candidates;      // every weight tried
  std::vector<double> held_out;       // mean squared prediction error on the held-out values, per weight
};

// The candidates: centre x 10^(kTvChoiceStep k), k = -kTvChoiceSteps..kTvChoiceSteps, each run
// for `iters` iterations of `method` (fista or fista-avg) with kTvHoldout of the pixels held out.
// `iters` should be the final solve's: stopping early smooths too, so at fewer iterations than
// the final solve a small weight looks better than it is (on the tuning split, 100 iterations
// before a 200-iteration solve chose a tenth of the best weight on two still scenes, -3.6 and
// -2.9 dB; docs/quality.md). psf, meas and weights as for run_baseline (meas scaled to a maximum of 1).
constexpr double kTvHoldout = 0.1;
constexpr int kTvChoiceSteps = 1;      // candidates each side of the centre
constexpr double kTvChoiceStep = 0.5;  // decades between candidates
constexpr int kTvChoiceMaxIters = 200;  // the final solve's iterations, up to this many (FISTA's default)
constexpr int kTvChoiceFrames = 25;     // at most this many frames (the first) are used to choose
// Where an inner candidate is best, the weight is refined to the vertex of the parabola
// through the three held-out errors around it (in log weight: at most a quarter decade from
// it), with no further solve; at an end of the range, that candidate. On the tuning split's 48
// cases where the plan runs FISTA-TV or averaged FISTA this gained 0.06 and 0.08 dB on average
// over the best candidate alone (docs/quality.md).
void refine_tv_choice(TvChoice& c);
TvChoice choose_tv(Backend& be, const Video& psf, const Video& meas, const std::string& method, float centre, int iters,
                   const Video& weights = {}, uint64_t seed = 1, const Observer& obs = {});
// The held-out test itself: kTvHoldout of the sensor pixels (the same in every frame) out of the
// data term, and the mean squared error with which a spec's reconstruction predicts them.
class HeldOutTest {
 public:
  HeldOutTest(Backend& be, const Video& psf, const Video& meas, const Video& weights, uint64_t seed);
  ~HeldOutTest();
  // spec's reconstruction on the kept values (its weights replaced), scored on the held-out ones.
  double error(BaselineSpec spec, const Observer& obs = {});

 private:
  Backend& be_;
  const Video psf_, meas_, weights_;  // copies: the callers' may be temporaries
  std::vector<bool> held_;
  Video kept_;
  std::unique_ptr<DiffuserModel> A_;
  BufferPtr xb_, ab_;
};

// The same choice for any FISTA method's spec (fista, fista-avg, fista-st: its temporal weight,
// norm, windows and iterations as the final solve's; its weights are the measurement weights):
// only its tv is chosen.
TvChoice choose_tv(Backend& be, const Video& psf, const Video& meas, const BaselineSpec& base, float centre, uint64_t seed = 1,
                   const Observer& obs = {});

}  // namespace stinr::pipeline
