#pragma once
// The proximal map of isotropic total variation, optionally with non-negativity:
//   x = argmin_x 1/2 ||x - b||^2 + mu TV(x)  [ + indicator(x >= 0) ],
//   TV(x) = sum_ij sqrt((x[i+1][j] - x[i][j])^2 + (x[i][j+1] - x[i][j])^2)  (forward differences,
//   zero past the last row / column), each frame and channel plane on its own,
// by FGP (Beck & Teboulle 2009, "Fast gradient-based algorithms for constrained total
// variation image denoising and deblurring", their lambda = mu) with a fixed number of
// iterations. Runs on any backend through fgp_primal, fgp_dual and axpby.
#include "backend/backend.hpp"
#include "core/video.hpp"

namespace stinr {

class TvProx {
 public:
  TvProx(Backend& be, Shape shape, int iterations);
  // x must not alias b. mu >= 0 (mu = 0 gives x = b, clipped at 0 when nonneg).
  void apply(const View& b, const View& x, float mu, bool nonneg);

 private:
  Backend& be_;
  Shape s_;
  int iters_;
  BufferPtr d0_, d1_;  // dual variables: 2 x the image size each
};

}  // namespace stinr
