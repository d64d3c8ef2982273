// The INR's options resolved against a preset or the plan, and checked (pipeline/inr_run.hpp):
// every setting's range, and what the data allows (the held-out fraction).
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/settings.hpp"
#include "pipeline/inr_run.hpp"

namespace stinr::pipeline {

void check_inr_options(const InrOptions& o, int frames) {
  const std::string preset = o.preset.value_or("auto");
  if (preset != "auto") inr_preset(preset);  // BadInput (SettingError "preset") names an unknown one
  check_setting("frames_per_step", o.frames_per_step, {1, double(std::max(1, frames))});
  if (o.tv && o.tv_factor) bad_setting("tv_factor", num(*o.tv_factor), "give tv or tv_factor, not both");
  // The overlap against a window given with it, before the data (the plan's window is checked in use).
  if (o.overlap && o.window && *o.window > 0 && *o.window < frames && *o.overlap > *o.window / 2)
    bad_setting("overlap", std::to_string(*o.overlap),
                "must be in [0, " + std::to_string(*o.window / 2) + "] (half a window) for windows of " + std::to_string(*o.window) + " frames");
  if (o.motion_gate && *o.motion_gate > 0 && o.motion_tv && *o.motion_tv > 0)
    bad_setting("motion_gate", num(*o.motion_gate), "does not go with the motion-TV prior (" + num(*o.motion_tv) + "): give one of them");
  if (o.motion && !*o.motion) {  // settings of the Motion MLP, given for a model without one
    const char* why = "applies to a model with motion, and motion is off";
    if (o.lr_motion) bad_setting("lr_motion", num(*o.lr_motion), why);
    if (o.motion_xy_levels) bad_setting("motion_xy_levels", std::to_string(*o.motion_xy_levels), why);
    if (o.motion_grid) bad_setting("motion_grid", std::to_string(*o.motion_grid), why);
    if (o.motion_prior) bad_setting("motion_prior", num(*o.motion_prior), why);
    if (o.motion_tv) bad_setting("motion_tv", num(*o.motion_tv), why);
    if (o.motion_gate) bad_setting("motion_gate", num(*o.motion_gate), why);
  }
  if (o.enc_max_freq) {
    const int f = *o.enc_max_freq;
    if (f < 1 || (f & (f - 1)) != 0 || f > (1 << 23))
      bad_setting("enc_max_freq", std::to_string(f), "must be a power of 2 from 1 to 2^23 (cycles across the image)");
  }
  if (o.warm_start_method && *o.warm_start_method != "fista" && *o.warm_start_method != "fista-st")
    bad_setting("warm_start_method", "'" + *o.warm_start_method + "'", "expected fista or fista-st");
  if (o.warm_start_method && *o.warm_start_method == "fista-st" && preset != "auto")
    bad_setting("warm_start_method", "'fista-st'", "takes the plan's space-time weights: needs the preset auto");
  if (o.precision && *o.precision != "fp32" && *o.precision != "fp16")
    bad_setting("precision", "'" + *o.precision + "'", "expected fp32 or fp16");
  if (o.output && *o.output != "sigmoid" && *o.output != "relu" && *o.output != "squareplus")
    bad_setting("output", "'" + *o.output + "'", "expected sigmoid, relu or squareplus");
}

InrConfig inr_config(const InrOptions& o, const std::optional<InrConfig>& base, int frames) {
  check_inr_options(o, frames);
  const std::string preset = o.preset.value_or("auto");
  // auto without the plan: small stands in.
  InrConfig cfg = base ? *base : inr_preset(preset == "auto" ? "small" : preset);
  if (o.motion) cfg.motion = *o.motion;
  if (o.enc_max_freq) cfg.enc_levels = int(std::lround(std::log2(double(*o.enc_max_freq)))) + 1;
  if (o.object_grid) cfg.object_grid = *o.object_grid > 0 ? grid_to(*o.object_grid) : GridConfig{};
  if (o.motion_grid) cfg.motion_grid = *o.motion_grid > 0 ? grid_to(*o.motion_grid) : GridConfig{};
  if (o.lr_grid) cfg.lr_grid = *o.lr_grid;
  if (o.tv) cfg.tv = *o.tv;
  if (o.iters) cfg.iterations = *o.iters;
  if (o.frames_per_step) cfg.frames_per_step = *o.frames_per_step;
  cfg.seed = o.seed.value_or(1);
  if (o.lr_object) cfg.lr_object = *o.lr_object;
  if (o.lr_motion) cfg.lr_motion = *o.lr_motion;
  if (o.lr_decay) cfg.lr_decay = *o.lr_decay;
  if (o.ema) cfg.ema = *o.ema;
  if (o.t_levels) cfg.t_levels = *o.t_levels;
  if (o.motion_xy_levels) cfg.motion_xy_levels = *o.motion_xy_levels;
  if (o.coarse_to_fine) cfg.coarse_to_fine = *o.coarse_to_fine;
  if (o.precision) cfg.half_storage = *o.precision == "fp16";
  if (o.output)
    cfg.output_kind = *o.output == "sigmoid" ? kOutputSigmoid : *o.output == "relu" ? kOutputRelu : kOutputSquareplus;
  return cfg;
}

InrOptions with_noise_grid(InrOptions o, const Plan& p, int frames, std::string* why) {
  if (o.preset.value_or("auto") != "fast" || o.object_grid) return o;
  o.object_grid = grid_finest(p);
  if (why)
    *why = "fast preset: a hash grid of finest level " + std::to_string(*o.object_grid) + " cells a side (" +
           std::to_string(kGridCellsPerCycle) + " per cycle of the " + std::to_string(p.enc_max_freq) +
           " cycles the plan resolves at " + num(p.noise.photons * frames, 3) + " photons per object)" +
           (p.solver != "inr" ? "; the plan itself would use " + p.solver + " here (--preset auto), which measured better "
                                "than the INR for such data (docs/inr.md)"
                              : "");
  return o;
}

double checked_holdout(double holdout, bool given, int window, int overlap, const Video& meas, const Video& weights) {
  if (!(holdout > 0)) return holdout;
  // Enough held-out values in every window for their loss to mean something: counted in the
  // smallest window (the last), over the values in the loss.
  const Shape& s = meas.shape;
  const int last = window_spans(s.frames, window, overlap).back().n;
  double kept = 0;
  for (size_t i = size_t(s.frames - last) * s.channels * s.plane(); i < meas.data.size(); ++i)
    kept += weights.data.empty() || weights.data[i] > 0.f;
  const double held = holdout * kept;
  if (held >= kMinHeldOut) return holdout;
  if (given)
    bad_setting("holdout", num(holdout), "holds out about " + num(held, 3) + " of a window's " + num(kept, 6) +
                                             " measurement values; validation needs at least " + std::to_string(kMinHeldOut) +
                                             ": give at least " + num(kMinHeldOut / std::max(kept, 1.0), 2) +
                                             " (at most 0.5), or 0 to turn it off");
  return 0;  // the default's fraction of data this small: no validation
}

}  // namespace stinr::pipeline
