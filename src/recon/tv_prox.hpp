#pragma once
// The proximal map of total variation, optionally with non-negativity:
//   x = argmin_x 1/2 ||x - b||^2 + mu TV(x)  [ + indicator(x >= 0) ],
// by FGP (Beck & Teboulle 2009, "Fast gradient-based algorithms for constrained total
// variation image denoising and deblurring", their lambda = mu) with a fixed number of
// iterations. Two TVs, with forward differences (zero past the last row, column and frame):
//   2-D        TV(x) = sum over frames, channels and pixels of sqrt(dy^2 + dx^2): each frame
//              and channel plane on its own (fgp_primal, fgp_dual);
//   space-time TV(x) = sum of sqrt(dy^2 + dx^2 + (mu_t dt)^2) (isotropic) or of
//              sqrt(dy^2 + dx^2) + mu_t |dt| (anisotropic in time), dt the change to the same
//              channel's pixel in the next frame: the frames of the shape as one video
//              (fgp_st_primal, fgp_st_dual). mu_t = 0 gives the 2-D values, bit for bit.
// Runs on any backend through those ops and axpby.
#include <optional>

#include "backend/backend.hpp"
#include "core/video.hpp"

namespace stinr {

// The temporal term of space-time TV.
struct TimeTerm {
  float weight = 1;        // mu_t >= 0: a change over one frame costs what a change over mu_t pixels does
  bool isotropic = true;   // one norm over (dy, dx, mu_t dt); false: |(dy, dx)| + mu_t |dt|
};

struct TvProxConfig {
  int iterations = 20;               // FGP iterations per apply, 1..100000
  std::optional<TimeTerm> time;      // space-time TV; none: 2-D TV per plane
  // Start each apply from the dual the previous one ended with (an inexact prox whose inputs
  // change little between calls, as FISTA's do); false: from zero every time.
  bool warm_start = false;
};

class TvProx {
 public:
  TvProx(Backend& be, Shape shape, const TvProxConfig& cfg);
  TvProx(Backend& be, Shape shape, int iterations) : TvProx(be, shape, TvProxConfig{iterations, std::nullopt, false}) {}
  // x must not alias b. mu >= 0 (mu = 0 gives x = b, clipped at 0 when nonneg).
  void apply(const View& b, const View& x, float mu, bool nonneg);
  // The dual a warm start continues from (components x the shape's size floats), for a state
  // to save and restore; zero before the first apply.
  size_t dual_size() const;
  std::vector<float> dual() const;
  void set_dual(const std::vector<float>& d);

 private:
  void primal(const View& b, const View& dual, const View& x, float mu, bool nonneg);
  void dual_step(const View& in, const View& x, const View& out, float mu);
  Backend& be_;
  Shape s_;
  TvProxConfig cfg_;
  uint32_t comps_ = 2;     // dual components per pixel: 2 (2-D) or 3 (space-time)
  BufferPtr d0_, d1_;      // dual variables: comps_ x the image size each
  bool kept_in_d0_ = true; // where the last apply's final dual is (the warm start's)
};

}  // namespace stinr
