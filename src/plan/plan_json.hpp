#pragma once
// A plan (src/plan) as the JSON that `stinr plan --json` prints and `reconstruct` writes to
// OUT/plan.json.
#include "core/json.hpp"
#include "plan/plan.hpp"

namespace stinr {

inline Json plan_json(const Plan& p) {
  Json j = Json::object();
  j.set("solver", p.solver).set("motion", p.motion).set("channels", p.channels).set("window", p.window).set("enc_max_freq", p.enc_max_freq);
  Json obj = Json::array();
  obj.push(p.object_depth).push(p.object_width);
  j.set("object", obj);
  if (p.motion) {
    Json m = Json::array();
    m.push(p.motion_depth).push(p.motion_width);
    j.set("motion_mlp", m);
  } else {
    j.set("motion_mlp", Json());
  }
  j.set("overlap", p.overlap).set("max_steps", p.max_steps).set("warm_start_steps", p.warm_start_steps);
  j.set("warm_start_tv", double(p.warm_start_tv)).set("holdout", p.holdout).set("motion_prior", double(p.motion_prior));
  j.set("motion_tv", double(p.motion_tv)).set("motion_gate", double(p.motion_gate)).set("frames_per_step", p.frames_per_step);
  j.set("tv", double(p.tv)).set("warm_start_solver", p.warm_start_solver);
  j.set("st_tv", double(p.st.tv)).set("st_tv_time", double(p.st.tv_time));
  j.set("photons_estimate", p.noise.photons).set("noise_gain", p.noise.gain);
  j.set("noise_gain_spatial", p.noise.gain_spatial).set("noise_gain_temporal", p.noise.gain_temporal);
  j.set("motion_ratio", p.noise.motion_ratio).set("pair_ratio", p.noise.pair_ratio);
  j.set("motion_z", p.noise.motion_z).set("pair_z", p.noise.pair_z);
  j.set("saturated_values", double(p.saturated));
  Json r = Json::array();
  for (const auto& s : p.reasons) r.push(s);
  j.set("reasons", r);
  return j;
}

}  // namespace stinr
