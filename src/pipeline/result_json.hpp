#pragma once
// A reconstruction's record, one set of keys for every caller: `stinr reconstruct`'s
// metrics.json and the Python module's `.info` are both this object (the command line adds what
// only it knows: the files, the backend, the display).
#include "core/json.hpp"
#include "core/metrics.hpp"
#include "pipeline/reconstruct.hpp"

namespace stinr::pipeline {

// A region's PSNR, or null where the truth has no pixels of it (a still scene has no moving ones).
Json region_psnr(const RegionMetrics& r);

// The method and what ran, its settings as used (the model for the INR, the network for the
// UDN, the weights for the baselines), the plan, the steps, times, residuals and scales, and
// against truth the quality (psnr_mean, ssim_mean, psnr_static, psnr_moving, eval_scale) and
// the motion's endpoint error. `preset`: the preset asked for (options.inr.preset).
Json result_json(const Result& r, const Options& o);

}  // namespace stinr::pipeline
