// What an INR config needs before it runs: its memory, and the values Inr refuses.
#include "inr/inr.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr {

namespace {
constexpr uint32_t kMaxPoints = kInrMaxPixels;
}

size_t inr_memory_bytes(const Shape& s, const InrConfig& cfg) {
  const size_t C = size_t(s.channels), frame = size_t(s.height) * s.width;
  // Points held at once: a step's frames when batched.
  const size_t B = cfg.batched_step ? size_t(std::max(1, std::min(cfg.frames_per_step, s.frames))) : 1, N = B * frame;
  const size_t motion_in = motion_input_width(cfg), object_in = object_input_width(cfg);
  const size_t mw = size_t(cfg.motion_width), ow = size_t(cfg.object_width);
  const size_t params = (cfg.motion ? mw * (motion_in + 1) + (size_t(cfg.motion_depth) - 1) * mw * (mw + 1) + 2 * (mw + 1) : 0) +
                        ow * (object_in + 1) + (size_t(cfg.object_depth) - 1) * ow * (ow + 1) + C * (ow + 1) + grid_floats(cfg) +
                        (cfg.motion && cfg.motion_gate > 0 ? gate_grid_params(s, 1).params() : 0);
  const size_t hidden = N * ((cfg.motion ? size_t(cfg.motion_depth) * mw : 0) + size_t(cfg.object_depth) * ow);
  const size_t acts = hidden + N * ((cfg.motion ? 2 : 0) + C);
  const size_t floats = params * (cfg.ema > 0 ? 5 : 4)          // parameters, gradient, Adam m and v, EMA
                        + (cfg.half_storage ? params / 2 + 1 : 0) // their half copy
                        + 2 * acts - (cfg.half_storage ? hidden / 2 : 0)  // activations (hidden: halves) and their gradients
                        + N * (motion_in + object_in + 8 + 5 * C) // inputs, grid, scratch images
                        + N * std::max(object_in, std::max(mw, ow))  // dL/d(input)
                        + size_t(s.frames) * C * frame           // the measurements
                        + 16 * (frame + (B > 1 ? N : 0)) * C     // the forward models (2x padding, spectra)
                        + 2 * grid_floats(cfg)                   // the grids' accumulator
                        + (cfg.motion && cfg.motion_grid.on() ? 3 * N : 0)  // (x, y, t) rows
                        + (cfg.motion && cfg.motion_tv > 0 && !cfg.batched_step
                               ? 4 * size_t(std::max(1, std::min(cfg.frames_per_step, s.frames))) * frame
                               : 0)  // the motion-TV prior's x' and gradient across chunks
                        + (cfg.motion && cfg.motion_gate > 0 ? 2 * N + 8 * frame + 2 * gate_grid_params(s, 1).params() : 0);  // the gate's
  return floats * sizeof(float);
}

void check_inr_config(const InrConfig& cfg, const Shape& s, const Shape& psf) {
  if (s.frames < 1) bad_input("INR: no measurement frames");
  if (psf.height != s.height || psf.width != s.width)
    bad_input("INR: the PSF is " + psf.str() + " but the measurements are " + s.str());
  if (cfg.motion_width < 1 || cfg.motion_depth < 1 || cfg.object_width < 1 || cfg.object_depth < 1)
    bad_input("INR: widths and depths must be >= 1");
  if (cfg.enc_levels < 0 || cfg.enc_levels > 24 || cfg.t_levels < 0 || cfg.t_levels > 24 || cfg.motion_xy_levels < 0 ||
      cfg.motion_xy_levels > 24)
    bad_input("INR: encoding levels must be 0..24");
  for (const GridConfig* g : {&cfg.object_grid, &cfg.motion_grid})
    if (g->on()) check_hash_encode_shape(grid_params(*g, 1, g == &cfg.motion_grid ? 3 : 2));
  if (cfg.frames_per_step < 1) bad_input("INR: frames per step must be >= 1");
  if (cfg.iterations < 0) bad_input("INR: iterations must be >= 0");
  if (cfg.half_storage && ((cfg.motion && cfg.motion_width % 2 != 0) || cfg.object_width % 2 != 0))
    bad_input("INR: precision fp16 stores hidden layers two values a word and needs even widths (Motion MLP " +
              std::to_string(cfg.motion_width) + ", Object MLP " + std::to_string(cfg.object_width) + ")");
  for (float v : {cfg.lr_object, cfg.lr_motion, cfg.lr_grid, cfg.lr_decay, cfg.output_scale})
    if (!(v > 0) || !std::isfinite(v)) bad_input("INR: learning rates, decay and output scale must be finite and > 0");
  if (!(cfg.ema >= 0 && cfg.ema < 1)) bad_input("INR: ema must be in [0, 1), got " + std::to_string(cfg.ema));
  if (!(cfg.motion_tv >= 0) || !std::isfinite(cfg.motion_tv) || !(cfg.motion_tv_eps > 0) || !std::isfinite(cfg.motion_tv_eps))
    bad_input("INR: the motion-TV weight must be finite and >= 0 and its smoothing finite and > 0");
  if (!(cfg.motion_gate >= 0) || !std::isfinite(cfg.motion_gate) || !(cfg.lr_gate > 0) || !std::isfinite(cfg.lr_gate) ||
      !(cfg.gate_delay >= 0 && cfg.gate_delay <= 0.5f))
    bad_input("INR: the motion gate's weight must be finite and >= 0, its learning rate finite and > 0, its delay in [0, 0.5]");
  if (cfg.motion_gate > 0 && cfg.motion_tv > 0) bad_input("INR: the motion gate and the motion-TV prior do not go together");
  if (size_t(s.height) * s.width > kMaxPoints)
    bad_input("INR: frames of " + std::to_string(s.height) + "x" + std::to_string(s.width) + " exceed " +
              std::to_string(kMaxPoints) + " pixels (downsample them)");
}

}  // namespace stinr
