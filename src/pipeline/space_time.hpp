#pragma once
// fista-st's settings from the data: the weights of space-time TV a run takes when they are not
// given, by the rule of the noise and motion measured on the measurements (plan/plan.hpp:
// fista_st_rule), lambda refined by the held-out choice (pipeline/tv_choice.hpp). For
// --method fista-st and for the plan's fista-st solver under --method inr. No I/O.
#include <cstdint>

#include "backend/backend.hpp"
#include "core/video.hpp"
#include "pipeline/baselines.hpp"
#include "pipeline/observer.hpp"
#include "pipeline/options.hpp"
#include "plan/plan.hpp"

namespace stinr::pipeline {

// The spec of a fista-st run on `meas` (scaled to a maximum of 1; the psf at sum 1): the options
// given, the rest from `noise` (measure_noise of the measurements as given, or the plan's):
// tv_time by the rule, tv by the rule refined by the held-out choice on the first
// kTvChoiceFrames frames (o.tv_choice "heldout", the default: on the tuning split +0.02 dB
// on the mean of moving cases, +0.23 on still and thin ones) or the rule alone ("rule"); a
// resume's tv as it was (no choice again). Notes say what was chosen and why.
BaselineSpec fista_st_spec(Backend& be, const Video& psf, const Video& meas, const FistaOptions& o, const NoiseStats& noise,
                           const Video& weights, uint64_t seed, const BaselineCheckpoint* resume, const Observer& obs);

}  // namespace stinr::pipeline
