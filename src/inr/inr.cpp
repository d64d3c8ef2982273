#include "inr/inr.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr {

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

namespace {
constexpr uint32_t kMaxPoints = kInrMaxPixels;
}

Inr::Inr(Backend& be, const Video& psf, const Video& meas, const InrConfig& cfg, const Video& weights)
    : be_(be), cfg_(cfg), motion_(be, store_), object_(be, store_) {
  const Shape& s = meas.shape;
  if (s.frames < 1) bad_input("INR: no measurement frames");
  if (psf.shape.height != s.height || psf.shape.width != s.width)
    bad_input("INR: the PSF is " + psf.shape.str() + " but the measurements are " + s.str());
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
    bad_input("INR: --precision fp16 stores hidden layers two values a word and needs even widths (Motion MLP " +
              std::to_string(cfg.motion_width) + ", Object MLP " + std::to_string(cfg.object_width) + ")");
  for (float v : {cfg.lr_object, cfg.lr_motion, cfg.lr_grid, cfg.lr_decay, cfg.output_scale})
    if (!(v > 0) || !std::isfinite(v)) bad_input("INR: learning rates, decay and output scale must be finite and > 0");
  if (!(cfg.ema >= 0 && cfg.ema < 1)) bad_input("INR: --ema must be in [0, 1), got " + std::to_string(cfg.ema));
  if (!(cfg.motion_tv >= 0) || !std::isfinite(cfg.motion_tv) || !(cfg.motion_tv_eps > 0) || !std::isfinite(cfg.motion_tv_eps))
    bad_input("INR: the motion-TV weight must be finite and >= 0 and its smoothing finite and > 0");
  if (!(cfg.motion_gate >= 0) || !std::isfinite(cfg.motion_gate) || !(cfg.lr_gate > 0) || !std::isfinite(cfg.lr_gate) ||
      !(cfg.gate_delay >= 0 && cfg.gate_delay <= 0.5f))
    bad_input("INR: the motion gate's weight must be finite and >= 0, its learning rate finite and > 0, its delay in [0, 0.5]");
  if (cfg.motion_gate > 0 && cfg.motion_tv > 0) bad_input("INR: the motion gate and the motion-TV prior do not go together");
  if (size_t(s.height) * s.width > kMaxPoints)
    bad_input("INR: frames of " + std::to_string(s.height) + "x" + std::to_string(s.width) + " exceed " +
              std::to_string(kMaxPoints) + " pixels (use --downsample)");
  shape_ = s;
  N_ = uint32_t(s.height) * uint32_t(s.width);
  B_ = cfg.batched_step ? uint32_t(std::min(cfg.frames_per_step, s.frames)) : 1u;
  if (size_t(B_) * N_ > kMaxPoints) B_ = std::max(1u, kMaxPoints / N_);  // the MLP kernels' dispatch
  motion_in_width_ = motion_input_width(cfg);
  object_in_width_ = object_input_width(cfg);

  // Layers and the flat parameter buffer: Motion MLP first, then Object MLP.
  auto add = [&](Mlp& net, uint32_t in, uint32_t out, bool relu) { net.add_layer(in, out, relu, &n_params_); };
  uint32_t in = motion_in_width_;
  if (cfg.motion) {
    for (int l = 0; l < cfg.motion_depth; ++l, in = uint32_t(cfg.motion_width)) add(motion_, in, uint32_t(cfg.motion_width), true);
    add(motion_, in, 2, false);
  }
  n_motion_params_ = n_params_;
  in = object_in_width_;
  for (int l = 0; l < cfg.object_depth; ++l, in = uint32_t(cfg.object_width)) add(object_, in, uint32_t(cfg.object_width), true);
  add(object_, in, uint32_t(s.channels), false);
  // The grids' tables after both MLPs: the motion grid's, then the object grid's.
  grid_offset_ = n_params_;
  motion_grid_offset_ = n_params_;
  if (cfg.motion && cfg.motion_grid.on()) n_params_ += grid_params(cfg.motion_grid, 1, 3).params();
  object_grid_offset_ = n_params_;
  if (cfg.object_grid.on()) n_params_ += grid_params(cfg.object_grid, 1, 2).params();
  gate_offset_ = n_params_;
  if (gated()) n_params_ += gate_grid_params(s, 1).params();

  // Seeded initialisation: He-uniform for ReLU layers (variance 2 / in), biases 0; the Object
  // MLP's last layer U(-1/sqrt(in), 1/sqrt(in)); the Motion MLP's last layer 0, so motion
  // starts at the identity.
  std::vector<float> p(n_params_, 0.f);
  Rng rng(cfg.seed);
  for (const auto* net : {&motion_, &object_})
    for (size_t l = 0; l < net->layers().size(); ++l) {
      const Mlp::Layer& L = net->layers()[l];
      const bool last = l + 1 == net->layers().size();
      if (last && net == &motion_) continue;
      const float a = last ? 1.f / std::sqrt(float(L.in)) : std::sqrt(6.f / float(L.in));
      for (size_t i = 0; i < size_t(L.in) * L.out; ++i) p[L.offset + i] = rng.uniform(-a, a);
    }
  // Tables: U(-1e-4, 1e-4), as Mueller et al.
  for (size_t i = grid_offset_; i < gate_offset_; ++i) p[i] = rng.uniform(-1e-4f, 1e-4f);
  for (size_t i = gate_offset_; i < n_params_; ++i) p[i] = kGateInit;
  // The Object MLP's output bias: the sigmoid-shaped output starts at a tenth of its scale
  // (s(-4/3) = 0.1), a dark scene, rather than at half of it.
  if (cfg.output_kind == kOutputSigmoid)
    for (uint32_t c = 0; c < object_.layers().back().out; ++c)
      p[object_.layers().back().offset + size_t(object_.layers().back().out) * object_.layers().back().in + c] = -4.f / 3.f;
  store_.params = be_.alloc(n_params_);
  be_.upload(*store_.params, p.data());
  std::fill(p.begin(), p.end(), 0.f);
  store_.grads = be_.alloc(n_params_);
  be_.upload(*store_.grads, p.data());
  adam_ = std::make_unique<Adam>(be_, n_params_, cfg.adam);
  if (cfg.ema > 0) avg_ = std::make_unique<ParameterAverage>(be_, *store_.params, cfg.ema);  // from the initialisation

  // Data and constant inputs.
  meas_ = be_.alloc(meas.data.size());
  be_.upload(*meas_, meas.data.data());
  if (!weights.data.empty()) {
    if (!(weights.shape == meas.shape)) bad_input("INR: the weights are " + weights.shape.str() + " but the measurements are " + s.str());
    weights_ = be_.alloc(weights.data.size());
    be_.upload(*weights_, weights.data.data());
  }
  // Each frame's measurement energy (weighted), for relative().
  frame_energy_.assign(size_t(s.frames), 0.0);
  for (int f = 0; f < s.frames; ++f)
    for (size_t i = 0; i < size_t(s.channels) * s.plane(); ++i) {
      const size_t e = size_t(f) * s.channels * s.plane() + i;
      const double v = double(meas.data[e]) * (weights.data.empty() ? 1.0 : weights.data[e]);
      frame_energy_[size_t(f)] += v * v;
    }
  // The pixel grid once per frame held at once (the warp adds it to B_ frames' motion).
  std::vector<float> grid(size_t(B_) * N_ * 2), ones(size_t(N_) * 2, 1.f);
  for (uint32_t b = 0; b < B_; ++b)
    for (int i = 0; i < s.height; ++i)
      for (int j = 0; j < s.width; ++j) {
        const size_t k = size_t(b) * N_ + size_t(i) * s.width + j;
        grid[2 * k] = float(2 * j + 1) / float(s.width) - 1.f;
        grid[2 * k + 1] = float(2 * i + 1) / float(s.height) - 1.f;
      }
  grid_ = be_.alloc(grid.size());
  be_.upload(*grid_, grid.data());
  ones_ = be_.alloc(ones.size());
  be_.upload(*ones_, ones.data());
  const uint32_t NB = B_ * N_;  // points held at once
  tbuf_ = be_.alloc(NB);
  motion_in_ = be_.alloc(cfg.motion ? size_t(NB) * motion_in_width_ : 1);
  if (gate_offset_ > grid_offset_) grid_acc_ = be_.alloc(2 * (gate_offset_ - grid_offset_));
  if (gated()) {
    const std::vector<float> zeros(2 * (n_params_ - gate_offset_), 0.f);
    gate_acc_ = be_.alloc(zeros.size());
    be_.upload(*gate_acc_, zeros.data());
    ga_ = be_.alloc(size_t(N_) * 2);
    gv_ = be_.alloc(size_t(N_) * 2);
    dm_ = be_.alloc(size_t(NB) * 2);
    gacc_ = be_.alloc(size_t(N_) * 2);
    gs_ = be_.alloc(size_t(N_) * 2);
  }
  if (cfg.motion && cfg.motion_grid.on()) xyt_ = be_.alloc(size_t(NB) * 3);
  uint32_t widest = std::max(object_in_width_, motion_in_width_);
  for (Mlp* net : {&motion_, &object_}) {
    if (net->empty()) continue;  // no Motion MLP
    net->plan(NB, N_, cfg.fused_mlp, cfg.half_storage);
    if (!net->fused()) widest = std::max(widest, uint32_t(net->widest()));
  }
  if (cfg.half_storage) {  // the half copy: one block per fused net (its layers back to back), else per layer
    size_t slots = 0;
    for (Mlp* net : {&motion_, &object_})
      if (!net->empty()) net->place_half(&slots);
    store_.hparams = be_.alloc(std::max<size_t>(slots, 1));
  }
  din_ = be_.alloc(size_t(NB) * widest);  // dL/d(an MLP's input)
  object_in_ = be_.alloc(size_t(NB) * object_in_width_);
  const size_t img = size_t(NB) * s.channels;
  img_ = be_.alloc(img);
  resid_ = be_.alloc(img);
  gimg_ = be_.alloc(img);
  // The per-layer path's scratch: two layer gradients to alternate between.
  const bool motion_layers = cfg.motion && !motion_.fused();
  if (!object_.fused() || motion_layers) {
    delta_a_ = be_.alloc(size_t(NB) * widest);
    delta_b_ = be_.alloc(size_t(NB) * widest);
  }
  if (cfg.motion && cfg.motion_tv > 0 && B_ < uint32_t(std::min(cfg.frames_per_step, s.frames)))
    motion_tv_buffers(size_t(std::min(cfg.frames_per_step, s.frames)));  // a step's frames in chunks
  A_ = std::make_unique<DiffuserModel>(be_, psf, 1);
  if (B_ > 1) A_batch_ = std::make_unique<DiffuserModel>(be_, psf, int(B_));
  shuffle_state_ = cfg.seed ^ 0x5DEECE66Dull;
}

float Inr::alpha() const {
  if (!(cfg_.coarse_to_fine > 0) || cfg_.iterations < 1) return 1e30f;
  const double ramp = double(cfg_.coarse_to_fine) * cfg_.iterations;
  if (k_ >= ramp) return 1e30f;  // every level at full weight: the plain encoding
  const int levels = cfg_.object_grid.on() ? cfg_.object_grid.levels : cfg_.enc_levels;
  return float(double(levels) * double(k_) / ramp);
}

float Inr::frame_time(int f) const { return shape_.frames > 1 ? 2.f * float(f) / float(shape_.frames - 1) - 1.f : 0.f; }

View Inr::table(const GridConfig& g, size_t offset, uint32_t dims) const {
  return View(*store_.params, offset, grid_params(g, 1, dims).params());
}

void Inr::build_motion_input(const std::vector<int>& frames, uint32_t per_frame, const View& coords, const View& motion_in) {
  const uint32_t W = motion_in_width_, n = uint32_t(frames.size()) * per_frame;
  for (size_t b = 0; b < frames.size(); ++b)  // t per point
    be_.axpby({per_frame, frame_time(frames[b]), 0.f}, View(*ones_, 0, per_frame), View(*tbuf_, b * per_frame, per_frame));
  if (cfg_.motion_grid.on()) {  // (x, y, t) rows, then the grid's features
    be_.encode({n, 2, 0, 3}, coords, View(*xyt_, 0, size_t(n - 1) * 3 + 2));
    be_.encode({n, 1, 0, 3}, View(*tbuf_, 0, n), View(*xyt_, 2, size_t(n - 1) * 3 + 1));
    be_.hash_encode(grid_params(cfg_.motion_grid, n, 3), View(*xyt_, 0, size_t(n) * 3), table(cfg_.motion_grid, motion_grid_offset_, 3),
                    motion_in.sub(0, size_t(n) * W));
    return;
  }
  const uint32_t xy = 2 * (1 + 2 * uint32_t(cfg_.motion_xy_levels));  // gamma(x, y), or x, y at 0 levels
  be_.encode({n, 2, uint32_t(cfg_.motion_xy_levels), W}, coords, motion_in.sub(0, size_t(n - 1) * W + xy));
  be_.encode({n, 1, uint32_t(cfg_.t_levels), W}, View(*tbuf_, 0, n), motion_in.sub(xy, size_t(n - 1) * W + W - xy));
}

void Inr::render_batch(const std::vector<int>& frames) {
  const uint32_t nb = uint32_t(frames.size()), n = nb * N_;
  // Coordinates and time, the Motion MLP, the warp x' = (x, y) + (dx, dy), the encoding, the
  // Object MLP and the output activation; every layer's output stays for the backward pass.
  const View grid(*grid_, 0, size_t(n) * 2);
  if (cfg_.motion) {
    build_motion_input(frames, N_, grid, *motion_in_);
    motion_.forward(n, *motion_in_);
    // The motion output becomes x' in place (the backward pass needs x', not (dx, dy)).
    const View xp = motion_.output(n);
    if (gated()) gate_forward(nb);
    be_.axpby({2 * n, 1.f, 1.f}, grid, xp);
    encode_object(n, xp);
  } else {  // a static scene: x' = x
    encode_object(n, grid);
  }
  object_.forward(n, *object_in_);
  // Point-major rows to planar frames, frame by frame (a frame's channels are its planes).
  const uint32_t C = uint32_t(shape_.channels);
  const View z = object_.output(n);
  for (uint32_t b = 0; b < nb; ++b)
    be_.inr_output({N_, C, cfg_.output_scale, cfg_.output_kind}, z.sub(size_t(b) * N_ * C, size_t(N_) * C),
                   View(*img_, size_t(b) * C * N_, size_t(C) * N_));
}

DiffuserModel& Inr::model(size_t frames) { return frames == 1 ? *A_ : *A_batch_; }

void Inr::encode_object(uint32_t n, const View& xp) {
  if (cfg_.object_grid.on())
    be_.hash_encode(grid_params(cfg_.object_grid, n, 2, alpha()), xp, table(cfg_.object_grid, object_grid_offset_, 2), *object_in_);
  else
    be_.encode({n, 2, uint32_t(cfg_.enc_levels), 0, alpha()}, xp, *object_in_);
}

void Inr::step() {
  const int F = shape_.frames, B = std::min(cfg_.frames_per_step, F);
  std::vector<int> batch;
  for (int b = 0; b < B; ++b) {
    if (order_pos_ >= order_.size()) {  // a new epoch: a fresh seeded shuffle
      order_.resize(size_t(F));
      for (int f = 0; f < F; ++f) order_[size_t(f)] = f;
      Rng rng(shuffle_state_++);
      for (int i = F - 1; i > 0; --i) std::swap(order_[size_t(i)], order_[size_t(rng.next() % uint64_t(i + 1))]);
      order_pos_ = 0;
    }
    batch.push_back(order_[order_pos_++]);
  }
  gradient(batch);
  // Adam, one group per part (the Motion MLP, the Object MLP, the grids' tables, the gate's
  // logits), learning rates decaying exponentially to lr * lr_decay.
  ++k_;
  const double decay = exponential_decay(double(cfg_.lr_decay), k_, cfg_.iterations);
  auto lr = [&](float base) { return float(base * decay * lr_scale_); };
  const size_t nm = n_motion_params_;
  adam_->update(k_, *store_.grads, *store_.params,
                {{0, nm, lr(cfg_.lr_motion)},
                 {nm, grid_offset_ - nm, lr(cfg_.lr_object)},
                 {grid_offset_, gate_offset_ - grid_offset_, lr(cfg_.lr_grid)},
                 {gate_offset_, n_params_ - gate_offset_, lr(cfg_.lr_gate)}});
  if (avg_) avg_->update(k_, *store_.params);
  last_batch_ = batch;
}

void Inr::gradient(const std::vector<int>& batch) {
  const uint32_t C = uint32_t(shape_.channels), plane = C * N_;
  step_points_ = uint32_t(batch.size()) * N_;
  if (cfg_.motion && cfg_.motion_tv > 0 && batch.size() > B_) motion_tv_batch(batch);
  if (gated()) be_.axpby({2 * N_, 0.f, 0.f}, *gacc_, *gacc_);  // zeros (the sums are finite)
  const float grad_scale = 2.f / (float(batch.size()) * float(C) * float(N_));
  // B_ frames at a time (a step's, when batched), one at a time for what is left, in order.
  for (size_t b0 = 0; b0 < batch.size();) {
    const size_t take = batch.size() - b0 >= B_ ? B_ : 1;
    const std::vector<int> frames(batch.begin() + long(b0), batch.begin() + long(b0 + take));
    const uint32_t nb = uint32_t(take), n = nb * N_;
    render_batch(frames);  // into img_, keeping every activation for the backward pass
    DiffuserModel& A = model(take);
    const View img(*img_, 0, size_t(nb) * plane), resid(*resid_, 0, size_t(nb) * plane), gimg(*gimg_, 0, size_t(nb) * plane);
    A.apply(img, resid);
    for (uint32_t b = 0; b < nb; ++b) {  // r = w (A img - y)
      const size_t f = size_t(frames[b]);
      const View r = resid.sub(size_t(b) * plane, plane);
      be_.axpby({plane, -1.f, 1.f}, View(*meas_, f * plane, plane), r);
      if (weights_) be_.vmul({plane}, View(*weights_, f * plane, plane), r);
    }
    A.adjoint(resid, gimg);
    be_.axpby({nb * plane, grad_scale, 0.f}, gimg, gimg);
    if (cfg_.tv > 0) {  // + (2 / M) mu dTV/dx, every rendered frame's planes
      const float eps = kTvEps * cfg_.output_scale;
      be_.tv_grad({uint32_t(shape_.width), uint32_t(shape_.height), nb * C, grad_scale * cfg_.tv, eps * eps}, img, gimg);
    }
    const View z = object_.output(n), dz = object_.top_delta(n);
    for (uint32_t b = 0; b < nb; ++b)
      be_.inr_output_backward({N_, C, cfg_.output_scale, cfg_.output_kind}, z.sub(size_t(b) * N_ * C, size_t(N_) * C),
                              gimg.sub(size_t(b) * plane, plane), dz.sub(size_t(b) * N_ * C, size_t(N_) * C));
    backward_batch(nb, b0 > 0, b0, batch.size());
    b0 += take;
  }
  // The tables' gradient was summed over the batch in fixed point: to floats once.
  if (grid_acc_) {
    const size_t ng = gate_offset_ - grid_offset_;
    be_.hash_grad_finalize({uint32_t(ng), 0}, *grid_acc_, View(*store_.grads, grid_offset_, ng));
  }
  if (gated()) gate_finalize();
}

std::vector<float> Inr::get(const Buffer& b) const {
  std::vector<float> v(n_params_);
  be_.download(View(const_cast<Buffer&>(b)), v.data());
  return v;
}
std::vector<float> Inr::parameter_values() const { return get(*store_.params); }
std::vector<float> Inr::gradient_values() const { return get(*store_.grads); }
void Inr::set_parameter_values(const std::vector<float>& p) {
  if (p.size() != n_params_) bad_input("INR: wrong number of parameters");
  be_.upload(*store_.params, p.data());
  if (avg_) be_.upload(*avg_->values(), p.data());  // the average restarts there too
}

InrState Inr::state() const {
  InrState s;
  s.k = k_;
  s.shuffle_state = shuffle_state_;
  s.order = order_;
  s.order_pos = order_pos_;
  s.last_batch = last_batch_;
  s.lr_scale = lr_scale_;
  s.params = get(*store_.params);
  s.adam_m = get(adam_->m());
  s.adam_v = get(adam_->v());
  if (avg_) s.ema = get(*avg_->values());
  return s;
}

void Inr::restore(const InrState& s) {
  const bool ok = s.params.size() == n_params_ && s.adam_m.size() == n_params_ && s.adam_v.size() == n_params_ &&
                  s.ema.size() == (avg_ ? n_params_ : 0) && s.k >= 0 && s.order_pos <= s.order.size();
  if (!ok) bad_input("INR: the saved state does not match this model (" + std::to_string(n_params_) + " parameters)");
  for (int f : s.order)
    if (f < 0 || f >= shape_.frames) bad_input("INR: the saved frame order names frame " + std::to_string(f));
  for (int f : s.last_batch)
    if (f < 0 || f >= shape_.frames) bad_input("INR: the saved batch names frame " + std::to_string(f));
  k_ = s.k;
  shuffle_state_ = s.shuffle_state;
  order_ = s.order;
  order_pos_ = size_t(s.order_pos);
  last_batch_ = s.last_batch;
  lr_scale_ = s.lr_scale;
  be_.upload(*store_.params, s.params.data());
  be_.upload(adam_->m(), s.adam_m.data());
  be_.upload(adam_->v(), s.adam_v.data());
  if (avg_) be_.upload(*avg_->values(), s.ema.data());
}

void Inr::backward_batch(uint32_t nb, bool accumulate, size_t b0, size_t frames) {
  // The Object MLP from dz down to dL/d(its input), the encoding's backward to dL/dx', which
  // is dL/d(dx, dy), then the Motion MLP (whose input's gradient only a motion grid needs).
  // A grid's table takes its gradient from dL/d(its features) (the MLP's input gradient).
  const uint32_t n = nb * N_;
  const GridConfig& og = cfg_.object_grid;
  const View dinput(*din_, 0, size_t(n) * object_in_width_);
  if (!cfg_.motion) {  // the encoding's input is the fixed grid: no gradient below the Object MLP
    object_.backward(nb, *object_in_, og.on() ? &dinput : nullptr, accumulate, scratch());
    if (og.on()) be_.hash_encode_backward(grid_params(og, n, 2, alpha()), View(*grid_, 0, size_t(n) * 2), dinput, object_acc());
    return;
  }
  object_.backward(nb, *object_in_, &dinput, accumulate, scratch());
  const View xp = motion_.output(n);
  if (og.on()) {
    const HashEncodeParams gp = grid_params(og, n, 2, alpha());
    be_.hash_encode_backward(gp, xp, dinput, object_acc());
    be_.hash_encode_backward_input(gp, xp, table(og, object_grid_offset_, 2), dinput, motion_.top_delta(n));
  } else {
    be_.encode_backward({n, 2, uint32_t(cfg_.enc_levels), 0, alpha()}, xp, dinput, motion_.top_delta(n));
  }
  add_motion_prior(n, b0, nb, frames);
  if (!cfg_.motion_grid.on()) {
    motion_.backward(nb, *motion_in_, nullptr, accumulate, scratch());
    return;
  }
  const View dmotion(*din_, 0, size_t(n) * motion_in_width_);
  motion_.backward(nb, *motion_in_, &dmotion, accumulate, scratch());
  be_.hash_encode_backward(grid_params(cfg_.motion_grid, n, 3), View(*xyt_, 0, size_t(n) * 3), dmotion,
                           View(*grid_acc_, 0, 2 * (object_grid_offset_ - motion_grid_offset_)));
}

View Inr::object_acc() const {
  const size_t off = 2 * (object_grid_offset_ - grid_offset_);
  return View(*grid_acc_, off, 2 * (gate_offset_ - object_grid_offset_));
}

double Inr::loss() { return last_batch_.empty() ? -1 : batch_loss(last_batch_); }

double Inr::relative(double loss) const {
  double e = 0, mean = 0;
  for (int f : last_batch_) e += frame_energy_[size_t(f)];
  for (double v : frame_energy_) mean += v / double(frame_energy_.size());
  // Values per frame over the batch's energy; a dark batch counts as a hundredth of a mean one.
  const double values = double(last_batch_.size()) * shape_.channels * N_;
  return loss * values / std::max(e, 0.01 * mean * double(last_batch_.size()) + 1e-30);
}

double Inr::batch_loss(const std::vector<int>& batch) {
  double tv = 0, motion = 0, motion_tv = 0;
  const double e = residual_energy(batch, weights_.get(), &tv, &motion, &motion_tv);
  const double values = double(batch.size()) * shape_.channels * N_, points = double(batch.size()) * N_;
  double gate = 0;
  if (gated()) {  // the gate's values of the last render (the same parameters)
    std::vector<float> g(size_t(N_) * 2);
    be_.download(*gv_, g.data());
    for (float v : g) gate += double(v) / double(g.size());
  }
  return (e + 2.0 * cfg_.tv * tv) / values + (cfg_.motion_l2 * motion + cfg_.motion_tv * motion_tv) / points +
         double(gate_weight()) * gate;
}

// Sum over `frames` of the squared residual A render - y, times `mask` where given; with tv and
// motion given, also the priors' sums over the same frames (in double, from the rendered
// frames and the warped points: what the gradient's tv_grad and motion prior differentiate).
double Inr::residual_energy(const std::vector<int>& frames, Buffer* mask, double* tv, double* motion, double* motion_tv) {
  const int C = shape_.channels;
  const uint32_t n = uint32_t(C) * N_;
  const bool priors = tv && motion && motion_tv && (cfg_.tv > 0 || cfg_.motion_l2 > 0 || cfg_.motion_tv > 0);
  double s = 0;
  std::vector<float> r(n), x(priors ? n : 0), xp(priors && cfg_.motion ? 2 * N_ : 0), grid(xp.size()), last_xp;
  if (!grid.empty()) be_.download(View(*grid_, 0, grid.size()), grid.data());
  const View img(*img_, 0, n), resid(*resid_, 0, n);
  const double eps = double(kTvEps) * cfg_.output_scale, W = shape_.width, H = shape_.height;
  for (int f : frames) {
    render_frame(f);
    if (priors) {
      be_.download(img, x.data());
      for (size_t o = 0; o < n; o += N_)
        for (size_t i = 0; i < size_t(H); ++i)
          for (size_t j = 0; j < size_t(W); ++j) {
            const double c = x[o + i * size_t(W) + j];
            const double dx = j + 1 < size_t(W) ? x[o + i * size_t(W) + j + 1] - c : 0;
            const double dy = i + 1 < size_t(H) ? x[o + (i + 1) * size_t(W) + j] - c : 0;
            *tv += std::sqrt(dx * dx + dy * dy + double(float(eps) * float(eps)));
          }
      if (!xp.empty()) {
        if (gated()) {  // the prior weighs the raw (dx, dy)
          be_.download(View(*dm_, 0, xp.size()), xp.data());
          for (float v : xp) *motion += double(v) * v;
        } else {
          be_.download(motion_.output(N_), xp.data());
          for (size_t i = 0; i < xp.size(); ++i) *motion += (double(xp[i]) - grid[i]) * (double(xp[i]) - grid[i]);
        }
        if (!last_xp.empty()) {  // the pair (previous frame, this one) of the motion-TV prior
          const double e2 = double(cfg_.motion_tv_eps) * cfg_.motion_tv_eps;
          for (size_t i = 0; i < xp.size(); i += 2) {
            const double ax = double(xp[i]) - last_xp[i], ay = double(xp[i + 1]) - last_xp[i + 1];
            *motion_tv += std::sqrt(ax * ax + ay * ay + e2);
          }
        }
        last_xp = xp;
      }
    }
    A_->apply(img, resid);
    be_.axpby({n, -1.f, 1.f}, View(*meas_, size_t(f) * n, n), resid);
    if (mask) be_.vmul({n}, View(*mask, size_t(f) * n, n), resid);
    be_.download(resid, r.data());
    for (float v : r) s += double(v) * v;
  }
  return s;
}

void Inr::set_holdout(const Video& mask) {
  if (!(mask.shape == shape_)) bad_input("INR: the held-out mask is " + mask.shape.str() + " but the measurements are " + shape_.str());
  holdout_ = be_.alloc(mask.data.size());
  be_.upload(*holdout_, mask.data.data());
  holdout_count_ = 0;
  for (float v : mask.data) holdout_count_ += v;
}


std::vector<float> Inr::rendered_values() const { return get(avg_ ? *avg_->values() : *store_.params); }

template <class F>
auto Inr::with_averaged(F&& f) {
  if (!avg_) return f();
  std::swap(store_.params, avg_->values());
  struct Back {
    Inr* self;
    ~Back() { std::swap(self->store_.params, self->avg_->values()); }
  } back{this};
  return f();
}

double Inr::holdout_loss() {
  if (!holdout_ || holdout_count_ <= 0) return -1;
  std::vector<int> all(size_t(shape_.frames));
  for (int f = 0; f < shape_.frames; ++f) all[size_t(f)] = f;
  return with_averaged([&] { return residual_energy(all, holdout_.get()) / holdout_count_; });
}

Video Inr::render() {
  return with_averaged([&] {
    Video out(shape_);
    for (int f = 0; f < shape_.frames; ++f) {
      render_frame(f);
      be_.download(View(*img_, 0, size_t(shape_.channels) * N_), out.plane(f, 0));
    }
    return out;
  });
}

std::vector<float> Inr::displacement(const std::vector<float>& xy, int frame) {
  const uint32_t n = uint32_t(xy.size() / 2);
  if (n == 0 || n > N_) bad_input("INR: displacement wants 1 to " + std::to_string(N_) + " points");
  if (!cfg_.motion) return std::vector<float>(xy.size(), 0.f);  // a static scene does not move
  auto pts = be_.alloc(xy.size());
  be_.upload(*pts, xy.data());
  return with_averaged([&] {
    build_motion_input({frame}, n, *pts, *motion_in_);
    motion_.forward(n, *motion_in_);
    const View d = motion_.output(n);
    if (gated()) {  // times the gate at the same points
      gate_values(*pts, n);
      be_.vmul({2 * n}, View(*gv_, 0, size_t(n) * 2), d);
    }
    std::vector<float> v(xy.size());
    be_.download(d, v.data());
    return v;
  });
}

}  // namespace stinr
