// What an INR config needs before it runs: its memory, and the values Inr refuses.
#include "inr/inr.hpp"

#include <algorithm>
#include <cmath>

#include "backend/counting_backend.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr {

namespace {
constexpr uint32_t kMaxPoints = kInrMaxPixels;
}

size_t inr_counted_floats(const Video& psf, const Video& meas, const InrConfig& cfg) {
  InrConfig dry = cfg;
  dry.iterations = 1;
  auto counting = make_counting_backend();
  {
    Inr model(*counting, psf, meas, dry);
    model.step();
    (void)model.loss();
    (void)model.render();
  }
  return counting->peak_floats();
}

size_t inr_memory_bytes(const Shape& s, const InrConfig& cfg) {
  // Only the frames a step holds are built (the step's buffers depend on them); the rest of the
  // measurements, held whole, are added.
  const int held = std::max(1, std::min(cfg.frames_per_step, s.frames));
  Video psf, meas;
  psf.shape = {1, s.channels, s.height, s.width};
  psf.data.assign(psf.shape.count(), 0.f);
  meas.shape = {held, s.channels, s.height, s.width};
  meas.data.assign(meas.shape.count(), 0.f);
  return (inr_counted_floats(psf, meas, cfg) + size_t(s.frames - held) * s.channels * s.plane()) * sizeof(float);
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
