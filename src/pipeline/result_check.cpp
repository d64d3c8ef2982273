#include "pipeline/result_check.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"

namespace stinr::pipeline {

void check_result(const std::string& method, const Video& rec, double residual, double zero_res) {
  float lo = 0, hi = 0;
  bool first = true;
  for (float v : rec.data) {
    if (!std::isfinite(v))
      throw Error(ErrorKind::Numerics, method + ": the reconstruction diverged (non-finite values); nothing was written");
    lo = first ? v : std::min(lo, v), hi = first ? v : std::max(hi, v), first = false;
  }
  const std::string hint = method == "inr" ? " (lower lr_object / lr_motion, or more iters)"
                           : method == "wiener" ? " (lower lambda)"
                                                : " (lower tv, or more iters)";
  // Constant: no pixel differs from another beyond float rounding of the largest value.
  if (!(hi - lo > 1e-6f * std::max(std::fabs(hi), std::fabs(lo))) || !(hi > 0))
    throw Error(ErrorKind::Numerics, method + ": the reconstruction is constant (" + num(hi) + ")" + hint +
                                         "; nothing was written");
  if (!(residual < zero_res))
    throw Error(ErrorKind::Numerics, method + ": the data residual " + num(residual) + " is no better than the zero image's " +
                                         num(zero_res) + hint + "; nothing was written");
}

void check_trajectories(const InrResult& r) {
  const double H = r.rec.shape.height, W = r.rec.shape.width;
  const Shape& s = r.motion.shape;
  for (int f = 0; f < s.frames; ++f)
    for (size_t i = 0; i < s.plane(); ++i) {
      const float dx = r.motion.plane(f, 0)[i], dy = r.motion.plane(f, 1)[i];
      if (!std::isfinite(dx) || !std::isfinite(dy) || std::fabs(dx) > 10 * W || std::fabs(dy) > 10 * H)
        throw Error(ErrorKind::Numerics, "inr: the motion field diverged (a displacement of (" + num(dx) + ", " + num(dy) +
                                             ") px in frame " + std::to_string(f) + "); lower lr_motion; nothing was written");
    }
}

}  // namespace stinr::pipeline
