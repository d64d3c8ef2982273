#include "pipeline/result_json.hpp"

#include <algorithm>

#include "core/version.hpp"
#include "plan/plan_json.hpp"

namespace stinr::pipeline {

Json region_psnr(const RegionMetrics& r) { return r.pixels > 0 ? Json(r.psnr) : Json(); }

Json result_json(const Result& r, const Options& o) {
  const bool inr = r.method == "inr";
  Json m = Json::object();
  m.set("method", r.method).set("solver", r.solver).set("stinr_version", version()).set("commit", commit());
  m.set("iterations", r.iterations).set("batches", r.batches).set("window", r.window);
  m.set("frames", r.frames.shape.frames).set("saturated_values", double(r.saturated));
  if (r.method == "wiener") m.set("lambda", double(r.lambda));
  else if (!inr && !r.udn) m.set("tv", double(r.tv));
  if (r.method == "admm") m.set("mu1", double(r.mu1)).set("mu2", double(r.mu2)).set("mu3", double(r.mu3));
  if (r.tv_time) {
    m.set("tv_time", double(*r.tv_time)).set("time_constant", double(*r.tv_time) >= kTimeConstantMu);
    m.set("tv_time_norm", r.tv_time_joint ? "joint" : "split").set("overlap", r.overlap);
  }
  if (inr && !r.inr) {  // the plan picked a baseline
    m.set("preset", "auto").set("tv", double(r.tv));
  }
  if (r.inr) {
    const InrResult& ir = *r.inr;
    const InrConfig& c = ir.config;
    m.set("preset", o.inr.preset.value_or("auto")).set("parameters", double(ir.parameters)).set("seconds_per_step", ir.seconds_per_step);
    m.set("frames_per_step", c.frames_per_step).set("enc_levels", c.enc_levels).set("enc_max_freq", 1 << std::max(0, c.enc_levels - 1));
    m.set("t_levels", c.t_levels).set("lr_object", double(c.lr_object)).set("lr_motion", double(c.lr_motion));
    m.set("lr_decay", double(c.lr_decay)).set("ema", double(c.ema)).set("motion_xy_levels", c.motion_xy_levels);
    m.set("inr_output_scale", double(c.output_scale)).set("seed", double(c.seed)).set("loss", ir.final_loss);
    m.set("noise_floor", r.noise_floor).set("holdout", r.holdout).set("held_out_step", ir.held_out_step);
    m.set("rollbacks", ir.rollbacks).set("steps", ir.steps).set("early_stops", ir.early_stops).set("motion", c.motion);
    m.set("object", std::to_string(c.object_depth) + "x" + std::to_string(c.object_width));
    m.set("precision", c.half_storage ? "fp16" : "fp32");
    m.set("object_grid", c.object_grid.finest()).set("motion_grid", c.motion && c.motion_grid.on() ? c.motion_grid.finest() : 0);
    if (c.object_grid.on() || c.motion_grid.on()) m.set("lr_grid", double(c.lr_grid));
  } else {
    m.set("rollbacks", r.rollbacks);
  }
  if (r.plan) m.set("plan", plan_json(*r.plan));
  if (r.udn) {
    const UdnConfig& c = *r.udn;
    m.set("preset", c.preset).set("scales", c.scales).set("channels_down", c.down).set("channels_up", c.up);
    m.set("channels_skip", c.skip).set("input_channels", c.input_channels).set("lr", double(c.lr));
    m.set("udn_warm_start", c.warm_start).set("noise_stop", c.noise_stop).set("seed", double(c.seed));
  }
  const double per_it = r.seconds / (double(std::max(1, r.iterations)) * std::max(1, r.batches));
  m.set("seconds_total", r.seconds).set("seconds_per_iteration", per_it);
  m.set("unit", kReconstructionUnit);
  m.set("output_scale", double(r.output_scale)).set("measurement_scale", double(r.measurement_scale));
  m.set("data_residual", r.residual).set("zero_residual", r.zero_residual);
  if (r.quality) {
    m.set("psnr_mean", r.quality->psnr_mean).set("ssim_mean", r.quality->ssim_mean).set("eval_scale", r.quality->scale);
    m.set("psnr_static", region_psnr(r.quality->static_region)).set("psnr_moving", region_psnr(r.quality->moving_region));
  }
  if (r.motion_error) m.set("motion_epe_px", r.motion_error->estimate.mean_px).set("motion_epe_zero_px", r.motion_error->zero_px);
  return m;
}

}  // namespace stinr::pipeline
