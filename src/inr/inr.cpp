#include "inr/inr.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr {

namespace {
constexpr uint32_t kMaxPoints = kInrMaxPixels;
}

Inr::Inr(Backend& be, const Video& psf, const Video& meas, const InrConfig& cfg, const Video& weights)
    : be_(be), cfg_(cfg), motion_(be, store_), object_(be, store_) {
  const Shape& s = meas.shape;
  check_inr_config(cfg, s, psf.shape);
  shape_ = s;
  N_ = uint32_t(s.height) * uint32_t(s.width);
  B_ = cfg.batched_step ? uint32_t(std::min(cfg.frames_per_step, s.frames)) : 1u;
  if (size_t(B_) * N_ > kMaxPoints) B_ = std::max(1u, kMaxPoints / N_);  // the MLP kernels' dispatch
  motion_in_width_ = motion_input_width(cfg);
  object_in_width_ = object_input_width(cfg);

  layout_parameters();
  allocate(psf, meas, weights);
  shuffle_state_ = cfg.seed ^ 0x5DEECE66Dull;
}

// The flat parameter buffer's layout (the MLPs' layers, the grids' tables, the gate's logits)
// and its seeded initialisation; the gradient, Adam and the average over it.
void Inr::layout_parameters() {
  const InrConfig& cfg = cfg_;
  const Shape& s = shape_;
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

}

// The data, the constant inputs, the parts' buffers for B_ frames and the forward models.
void Inr::allocate(const Video& psf, const Video& meas, const Video& weights) {
  allocate_data(meas, weights);
  allocate_points();
  allocate_networks();
  allocate_encodings();
  A_ = std::make_unique<DiffuserModel>(be_, psf, 1);
  if (B_ > 1) A_batch_ = std::make_unique<DiffuserModel>(be_, psf, int(B_));
}

// The measurements and their weights on the device; each frame's measurement energy
// (weighted), for relative().
void Inr::allocate_data(const Video& meas, const Video& weights) {
  const Shape& s = shape_;
  meas_ = be_.alloc(meas.data.size());
  be_.upload(*meas_, meas.data.data());
  if (!weights.data.empty()) {
    if (!(weights.shape == meas.shape)) bad_input("INR: the weights are " + weights.shape.str() + " but the measurements are " + s.str());
    weights_ = be_.alloc(weights.data.size());
    be_.upload(*weights_, weights.data.data());
  }
  frame_energy_.assign(size_t(s.frames), 0.0);
  for (int f = 0; f < s.frames; ++f)
    for (size_t i = 0; i < size_t(s.channels) * s.plane(); ++i) {
      const size_t e = size_t(f) * s.channels * s.plane() + i;
      const double v = double(meas.data[e]) * (weights.data.empty() ? 1.0 : weights.data[e]);
      frame_energy_[size_t(f)] += v * v;
    }
}

// The per-point buffers: the pixel grid once per frame held at once (the warp adds it to B_
// frames' motion), the times, the Motion MLP's input, the gate's state.
void Inr::allocate_points() {
  const InrConfig& cfg = cfg_;
  const Shape& s = shape_;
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
}

// The MLPs' plans (fused or per layer, the fp16 copy) and the buffers between them: their input
// gradient, the Object MLP's input, the image, residual and its gradient, the per-layer scratch.
void Inr::allocate_networks() {
  const InrConfig& cfg = cfg_;
  const Shape& s = shape_;
  const uint32_t NB = B_ * N_;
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
}

// The encodings: the Object MLP's of x' (a grid's gradient into grid_acc_ after the motion
// grid's), and the Motion MLP's grid of (x, y, t) when it has one.
void Inr::allocate_encodings() {
  const InrConfig& cfg = cfg_;
  const GridConfig& og = cfg.object_grid;
  object_enc_ = og.on() ? grid_encoding(be_, og, 2, store_, object_grid_offset_,
                                        View(*grid_acc_, 2 * (object_grid_offset_ - grid_offset_), 2 * (gate_offset_ - object_grid_offset_)))
                        : frequency_encoding(be_, 2, uint32_t(cfg.enc_levels));
  if (cfg.motion && cfg.motion_grid.on())
    motion_grid_enc_ = grid_encoding(be_, cfg.motion_grid, 3, store_, motion_grid_offset_,
                                     View(*grid_acc_, 0, 2 * (object_grid_offset_ - motion_grid_offset_)));
}

float Inr::alpha() const {
  const int levels = cfg_.object_grid.on() ? cfg_.object_grid.levels : cfg_.enc_levels;
  return CoarseToFine{cfg_.coarse_to_fine, cfg_.iterations, levels}.alpha(k_);
}

float Inr::frame_time(int f) const { return shape_.frames > 1 ? 2.f * float(f) / float(shape_.frames - 1) - 1.f : 0.f; }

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
  if (avg_) avg_->reset(p);  // the average restarts there too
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
  s.adam = adam_->state();
  if (avg_) s.ema = avg_->state();
  return s;
}

void Inr::restore(const InrState& s) {
  const bool ok = s.params.size() == n_params_ && s.adam.m.size() == n_params_ && s.adam.v.size() == n_params_ &&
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
  adam_->restore(s.adam);
  if (avg_) avg_->restore(s.ema);
}

}  // namespace stinr
