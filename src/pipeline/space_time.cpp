#include "pipeline/space_time.hpp"

#include <algorithm>
#include <string>

#include "core/format.hpp"
#include "core/settings.hpp"
#include "pipeline/tv_choice.hpp"

namespace stinr::pipeline {

BaselineSpec fista_st_spec(Backend& be, const Video& psf, const Video& meas, const FistaOptions& o, const NoiseStats& noise,
                           const Video& weights, uint64_t seed, const BaselineCheckpoint* resume, const Observer& obs) {
  const Shape& s = meas.shape;
  BaselineSpec spec = baseline_spec("fista-st", o);
  const SpaceTimeWeights rule = fista_st_rule(noise, s.frames);
  if (!o.tv_time) spec.tv_time = rule.tv_time;
  const std::string why = "about " + num(noise.photons, 3) + " photons at the brightest pixel of a frame, motion " +
                          num(std::max(noise.motion_z, noise.pair_z), 3) + " standard deviations from noise alone";
  if (!o.tv_time)
    obs.note("fista-st: tv_time " + (spec.time_constant() ? std::string("at its time-constant limit (one image a window)") : num(spec.tv_time, 3)) +
             " from the motion, " + why + " (the plan's rule; --tv-time sets it)");
  if (resume) {  // the weight of the run it continues
    spec.tv = resume->tv;
    return spec;
  }
  if (o.tv) return spec;
  spec.tv = rule.tv;
  const std::string choice = o.tv_choice.value_or("heldout");
  if (choice == "rule") {
    obs.note("fista-st: tv " + num(spec.tv, 3) + " from the noise, " + why + " (the plan's rule; --tv sets it)");
    return spec;
  }
  // The held-out choice on the first frames (a long video's first windows tell), with the run's
  // windows and iterations.
  const int n = std::min(s.frames, kTvChoiceFrames);
  BaselineSpec base = spec;
  base.weights = weights.data.empty() ? Video() : weights.frames(0, n);
  if (base.window > n) base.window = 0;
  spec.tv = choose_tv(be, psf, meas.frames(0, n), base, rule.tv, seed, obs).tv;
  return spec;
}

}  // namespace stinr::pipeline
