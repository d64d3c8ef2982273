#include "pipeline/inr_services.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/rng.hpp"
#include "inr/output_range.hpp"
#include "pipeline/inr_driven.hpp"
#include "recon/drive.hpp"

namespace stinr::pipeline {

InrConfig with_noise_priors(InrConfig cfg, const InrSpec& spec, const Shape& s) {
  // A pixel is 1 / px in the INR's coordinates (the image spans 2).
  const double px = 0.25 * (s.width + s.height);
  if (spec.motion_prior > 0 && spec.noise_floor > 0) cfg.motion_l2 = float(spec.motion_prior * spec.noise_floor / s.channels * px * px);
  if (spec.motion_tv > 0 && spec.noise_floor > 0) {
    cfg.motion_tv = float(spec.motion_tv * spec.noise_floor / s.channels * px);
    cfg.motion_tv_eps = float(kMotionTvEpsPx / px);
  }
  if (spec.motion_gate > 0 && spec.noise_floor > 0) cfg.motion_gate = float(spec.motion_gate * spec.noise_floor / s.channels);
  return cfg;
}

void fit_memory_budget(Backend& be, const Shape& w, const std::string& preset, InrConfig& cfg, const Observer& obs) {
  double need = double(inr_memory_bytes(w, cfg));
  const double have = double(be.memory_bytes());
  if (have > 0 && need > 0.9 * have && cfg.batched_step) {
    // A step's frames together hold their activations together: frame by frame needs less.
    InrConfig one = cfg;
    one.batched_step = false;
    const double less = double(inr_memory_bytes(w, one));
    if (less < need) {
      if (less <= 0.9 * have)
        obs.note("the INR runs each step frame by frame: the batched step needs about " + num(need / (1 << 20), 4) +
                 " MiB of the " + num(have / (1 << 20), 4) + " MiB available (same results, slower on a GPU)");
      cfg.batched_step = false;
      need = less;
    }
  }
  if (!(have > 0 && need > 0.9 * have)) return;
  auto mib = [](double b) { return num(b / (1 << 20), 4) + " MiB"; };
  std::string fits;  // what would fit: a smaller preset, more downsampling
  for (const char* p : {"medium", "small", "tiny"}) {
    InrConfig c = inr_preset(p);
    c.batched_step = false;  // the least it needs
    c.enc_levels = cfg.enc_levels, c.t_levels = cfg.t_levels, c.motion_xy_levels = cfg.motion_xy_levels, c.ema = cfg.ema;
    const double b = double(inr_memory_bytes(w, c));
    if (b <= 0.9 * have && b < need) {
      fits = "the preset " + std::string(p) + " (about " + mib(b) + ")";
      break;
    }
  }
  for (int d = 2; d <= 16; d *= 2) {
    Shape ws = w;
    ws.height /= d, ws.width /= d;
    if (ws.height < kInrMinSide || ws.width < kInrMinSide) break;
    const double b = double(inr_memory_bytes(ws, cfg));
    if (b <= 0.9 * have) {
      fits += (fits.empty() ? "" : ", or ") + std::to_string(d) + "x more downsampling (about " + mib(b) + ")";
      break;
    }
  }
  throw Error(ErrorKind::OutOfResources,
              "the INR needs about " + mib(need) + " for frames of " + std::to_string(w.height) + "x" + std::to_string(w.width) +
                  " (preset " + preset + "), " +
                  (be.kind() == BackendKind::Cpu ? "the machine has " + mib(have) + " available"
                                                 : "the device " + be.device_name() + " has " + mib(have)) +
                  (fits.empty() ? ": nothing smaller fits either" : "; this would fit: " + fits));
}

Video hold_out(Video& w, const Shape& y, double fraction, uint64_t seed, int f0) {
  if (!(fraction > 0)) return Video();
  Video held(y);
  if (w.data.empty()) w = Video(y, 1.f);
  Rng rng(seed * 1000003ull + uint64_t(f0) + 17);
  for (size_t i = 0; i < held.data.size(); ++i)
    if (rng.uniform() < fraction && w.data[i] != 0.f) held.data[i] = 1.f, w.data[i] = 0.f;
  return held;
}

std::vector<float> warm_start_fit(Backend& be, InrConfig& cfg, const Video& target, int steps, int f0, bool resumed_run,
                                  const DivergenceGuard& guard, const Observer& obs) {
  const Shape& s = target.shape;
  const int n = s.frames;
  Video delta(Shape{1, s.channels, s.height, s.width});
  for (int c = 0; c < s.channels; ++c) delta.at(0, c, s.height / 2, s.width / 2) = 1.f;
  const std::string frames = std::to_string(f0) + "-" + std::to_string(f0 + n - 1);
  for (int widen = 0;; ++widen) {
    InrConfig warm = cfg;
    warm.iterations = steps;
    warm.tv = 0;  // its target, FISTA-TV's frames, carries the prior already
    Inr pre(be, delta, target, warm);
    {  // the same drive loop and guard, towards the warm start's frames
      const std::string label = "inr warm start " + frames;
      const Progress progress(obs, label, warm.iterations);
      InrDriven driven{pre, warm};
      DriveHooks hooks;
      hooks.loss_every = std::max(1, warm.iterations / 5);
      hooks.on_step = [&](int it, double loss) { progress.step(it, loss); };
      hooks.on_rollback = [&](const std::string& what) { obs.note(what); };
      hooks.loss_name = "loss", hooks.halved = "learning rates";
      hooks.stop = [&] { return obs.stopped(); };
      drive(driven, label, std::numeric_limits<double>::infinity(), guard, hooks);
      if (obs.stopped())
        throw Error(ErrorKind::Interrupted, "interrupted in the INR's warm start of frames " + frames + " (" +
                                                std::to_string(pre.iteration()) + " of " + std::to_string(warm.iterations) +
                                                " steps), before " +
                                                (f0 > 0 || resumed_run ? "the window's first step" : "the INR's first step") +
                                                ": the last checkpoint (if any) is where a resume starts; rerun or resume it");
    }
    const double at = cfg.output_kind == kOutputSigmoid ? at_ceiling(pre.render(), cfg.output_scale) : 0;
    if (at <= kCeilingFraction || widen >= kMaxWidenings) return pre.rendered_values();
    obs.note("inr: " + num(100 * at, 3) + "% of the warm start's values reached the output ceiling " + num(cfg.output_scale, 4) +
             ": widening it to " + num(cfg.output_scale * kWidening, 4));
    cfg.output_scale *= kWidening;
  }
}

double WindowResidual::operator()(const Video& r) {
  double sum = 0;
  for (double v : per_frame(r)) sum += v;
  return sum;
}

std::vector<double> WindowResidual::per_frame(const Video& r) {
  auto xb = be_.alloc(r.data.size()), ab = be_.alloc(r.data.size());
  be_.upload(*xb, r.data.data());
  A_.apply(*xb, *ab);
  std::vector<float> ax(r.data.size());
  be_.download(*ab, ax.data());
  const size_t frame = size_t(r.shape.channels) * r.shape.plane();
  std::vector<double> sums(size_t(r.shape.frames), 0.0);
  for (size_t i = 0; i < ax.size(); ++i)
    if (w_.data.empty() || w_.data[i] != 0.f) sums[i / frame] += 0.5 * double(ax[i] - y_.data[i]) * (ax[i] - y_.data[i]);
  return sums;
}

void window_motion(Inr& inr, int f0, int n, Video& motion) {
  const Shape& s = motion.shape;
  std::vector<float> xy(2 * s.plane());
  for (int py = 0; py < s.height; ++py)
    for (int px = 0; px < s.width; ++px) {
      xy[2 * (size_t(py) * s.width + px)] = float(2 * px + 1) / float(s.width) - 1.f;
      xy[2 * (size_t(py) * s.width + px) + 1] = float(2 * py + 1) / float(s.height) - 1.f;
    }
  for (int f = 0; f < n; ++f) {
    const std::vector<float> d = inr.displacement(xy, f);
    float *mx = motion.plane(f0 + f, 0), *my = motion.plane(f0 + f, 1);
    for (size_t i = 0; i < s.plane(); ++i) mx[i] = d[2 * i] * float(s.width) / 2.f, my[i] = d[2 * i + 1] * float(s.height) / 2.f;
  }
}

}  // namespace stinr::pipeline
