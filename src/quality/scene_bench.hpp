#pragma once
// One case of the scene benchmark, run: its video simulated (procedural scene, PSF, Poisson
// noise), FISTA-TV frame by frame and on the mean of the frames at every weight of a grid (the
// best chosen on the truth: a generous baseline), and stinr's default (`reconstruct --method inr`
// with no options: the plan), each scored against the truth. No I/O: the caller writes.
#include <optional>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "core/json.hpp"
#include "core/video.hpp"
#include "pipeline/observer.hpp"
#include "pipeline/options.hpp"
#include "pipeline/reconstruct.hpp"
#include "quality/cases.hpp"
#include "quality/score.hpp"

namespace stinr::quality {

struct CaseData {
  BenchCase c;
  std::string description;          // the scene, in words
  Video truth, truth_motion;        // [0, 1]; the reference field to frame 0
  Video psf;                        // one frame, sum 1 per channel
  Video meas;                       // digital numbers (16 bits)
};

// real_psf: the real DiffuserCam PSF at full resolution, background removed (only the real
// kinds need it: BadInput naming the case when it is empty or smaller than the case needs).
CaseData make_case(Backend& be, const BenchCase& c, const Video& real_psf);

struct MethodScore {
  std::string method, solver;  // as asked, what ran (the plan's choice under the default)
  float tv = 0;                // FISTA-TV's weight (the plan's, for the default's FISTA solvers)
  std::optional<float> tv_time;  // fista-st's temporal weight, and its norm
  bool joint = true;
  Quality q;
  double seconds = 0;          // wall time of the whole call, planning and warm start included
};

// FISTA-TV (`method` fista or fista-avg) at the weights 1e-4 x 10^(k/2), k = -1..5 (3e-5 to 3e-2),
// continued past an end of the grid while the end is the best; `best` by PSNR on the truth.
struct Sweep {
  std::vector<MethodScore> runs;
  size_t best = 0;
  Video best_frames;
};
Sweep tv_sweep(Backend& be, const CaseData& d, const std::string& method, const pipeline::Observer& obs = {});

// fista-st over a grid (the space-time rule's tuning, docs/baselines.md): for each temporal
// weight of kStGridMu with the joint norm, then halving it below the lowest or doubling it
// above the highest while that end's best is the best of all (to 1/16 and 16), and for each of
// kStGridSplitMu with the split norm: lambda at centre x 10^(k/2), k = -1..1, continued past
// an end while that end is the best (up to three more half-decades each way). The time-constant
// limit is averaged FISTA (its sweep). Every run's score; `best` by PSNR.
inline const std::vector<float> kStGridMu = {0.25f, 0.5f, 1.f, 2.f};
inline const std::vector<float> kStGridSplitMu = {0.5f, 1.f};
Sweep st_grid(Backend& be, const CaseData& d, float centre, bool split = true, const pipeline::Observer& obs = {});
// The joint norm's lines at these temporal weights only (no extension, no split lines).
Sweep st_lines(Backend& be, const CaseData& d, float centre, const std::vector<float>& mu, const pipeline::Observer& obs = {});

// stinr's default: pipeline::reconstruct(method "inr", `inr`) (no options: the plan), its quality,
// and for the INR its output ceiling's occupancy and its motion against the truth.
struct DefaultRun {
  MethodScore score;
  pipeline::Result result;
  double at_ceiling = 0;                   // fraction of the INR's values at its ceiling (inr/output_range.hpp: at_ceiling)
  std::optional<MotionQuality> motion;     // when the INR ran with a Motion MLP over one window
};
DefaultRun run_default(Backend& be, const CaseData& d, const pipeline::InrOptions& inr, const pipeline::Observer& obs = {});
// Another method (or the INR with other options) as the benchmark's variant: `options` with its
// method, scored as the default is.
DefaultRun run_variant(Backend& be, const CaseData& d, pipeline::Options options, const pipeline::Observer& obs = {});

// The records the benchmark writes (and its summary reads back).
Json case_json(const CaseData& d);
Json score_json(const MethodScore& s);
Json sweep_json(const Sweep& s);
Json default_json(const DefaultRun& r);

}  // namespace stinr::quality
