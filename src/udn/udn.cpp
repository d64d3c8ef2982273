#include "udn/udn.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/settings.hpp"

namespace stinr {

// The layers in forward order and the arenas' layout; built without a backend, so the memory
// budget can be checked before anything is allocated.
struct UdnGraph {
  enum class Kind { Conv, Bn, Lrelu, Up };
  struct Tensor {
    int c = 0, h = 0, w = 0;
    size_t off = 0;   // in the activation arena (and, unless aliased, in the gradient arena)
    int parent = -1;  // a part of a concatenation: its parent, and its offset in the parent
    size_t rel = 0;
    int alias = -1;   // its gradient is this tensor's: the output of the BN or LReLU it feeds
    size_t size() const { return size_t(c) * h * w; }
  };
  struct Layer {
    Kind kind;
    int in = -1, out = -1;
    size_t poff = 0, soff = 0;  // parameters (Conv: W then b; Bn: gamma then beta), Bn statistics
    Conv2dParams conv{};
    BatchNormParams bn{};
    UpsampleParams up{};
    bool grad_in = true;      // the input's gradient is needed (not for the network's input)
    bool accumulate = false;  // another layer's backward pass wrote it first
  };

  UdnConfig cfg;
  std::vector<Tensor> t;
  std::vector<Layer> layers;
  size_t arena = 0, params = 0, stats = 0, scratch = 0;
  int input = -1, top = -1;

  UdnGraph(const UdnConfig& c, int channels, int H, int W) : cfg(c) {
    input = tensor(cfg.input_channels, H, W);
    const int u = scale(0, input);
    top = conv(u, channels, 1, 1);
    // Backward order: a tensor read by two layers gets its gradient from the later one first,
    // then the earlier one's is added (through the scratch buffer).
    std::vector<bool> written(t.size(), false);
    for (auto l = layers.rbegin(); l != layers.rend(); ++l) {
      if (l->kind != Kind::Conv && l->kind != Kind::Up) continue;
      if (!l->grad_in) continue;
      l->accumulate = written[size_t(l->in)];
      written[size_t(l->in)] = true;
      if (l->accumulate) scratch = std::max(scratch, t[size_t(l->in)].size());
    }
  }

  int tensor(int c, int h, int w) {
    Tensor x;
    x.c = c, x.h = h, x.w = w, x.off = arena;
    arena += x.size();
    t.push_back(x);
    return int(t.size()) - 1;
  }
  int part(int parent, size_t rel, int c) {
    Tensor x;
    x.c = c, x.h = t[size_t(parent)].h, x.w = t[size_t(parent)].w;
    x.parent = parent, x.rel = rel, x.off = t[size_t(parent)].off + rel;
    t.push_back(x);
    return int(t.size()) - 1;
  }
  int conv(int in, int cout, int k, int stride, int out = -1) {
    const Tensor x = t[size_t(in)];
    Layer l{Kind::Conv};
    l.conv = Conv2dParams{uint32_t(x.c), uint32_t(cout), uint32_t(x.h), uint32_t(x.w), uint32_t(k), uint32_t(stride), 0};
    if (out < 0) out = tensor(cout, int(l.conv.oh()), int(l.conv.ow()));
    l.in = in, l.out = out, l.poff = params, l.grad_in = in != input;
    params += l.conv.weights();
    layers.push_back(l);
    return out;
  }
  int bn(int in, int out = -1) {
    const Tensor x = t[size_t(in)];
    if (out < 0) out = tensor(x.c, x.h, x.w);
    Layer l{Kind::Bn};
    l.bn = BatchNormParams{uint32_t(x.c), uint32_t(x.h * x.w), cfg.bn_eps};
    l.in = in, l.out = out, l.poff = params, l.soff = stats;
    params += 2 * size_t(x.c), stats += 3 * size_t(x.c);
    t[size_t(in)].alias = out;
    layers.push_back(l);
    return out;
  }
  int lrelu(int in, int out = -1) {
    const Tensor x = t[size_t(in)];
    if (out < 0) out = tensor(x.c, x.h, x.w);
    Layer l{Kind::Lrelu};
    l.in = in, l.out = out;
    t[size_t(in)].alias = out;
    layers.push_back(l);
    return out;
  }
  int conv_bn_lrelu(int in, int cout, int k, int stride, int out = -1) { return lrelu(bn(conv(in, cout, k, stride)), out); }
  int upsample(int in, int out) {
    const Tensor x = t[size_t(in)];
    Layer l{Kind::Up};
    l.up = UpsampleParams{uint32_t(x.c), uint32_t(x.h), uint32_t(x.w)};
    l.in = in, l.out = out;
    layers.push_back(l);
    return out;
  }
  // Scale i from its input x: the class comment's layers; returns its output.
  int scale(int i, int x) {
    const int h = t[size_t(x)].h, w = t[size_t(x)].w;
    const bool last = i == cfg.scales - 1;
    const int k = last ? cfg.down : cfg.up;  // channels coming up from below
    const int cat = tensor(cfg.skip + k, h, w);
    if (cfg.skip > 0) conv_bn_lrelu(x, cfg.skip, 1, 1, part(cat, 0, cfg.skip));
    int d = conv_bn_lrelu(x, cfg.down, 3, 2);
    d = conv_bn_lrelu(d, cfg.down, 3, 1);
    const int below = last ? d : scale(i + 1, d);
    upsample(below, part(cat, size_t(cfg.skip) * h * w, k));
    const int b = bn(cat);
    return conv_bn_lrelu(conv_bn_lrelu(b, cfg.up, 3, 1), cfg.up, 1, 1);
  }
  size_t goff(int i) const {
    const Tensor& x = t[size_t(i)];
    if (x.parent >= 0) return goff(x.parent) + x.rel;
    if (x.alias >= 0) return goff(x.alias);
    return x.off;
  }
};

const std::vector<std::string>& udn_presets() {
  static const std::vector<std::string> p = {"udn-small", "udn-paper"};
  return p;
}

UdnConfig udn_preset(const std::string& name) {
  UdnConfig c;
  c.preset = name;
  if (name == "udn-paper") {
    c.scales = 5, c.down = 128, c.up = 128, c.skip = 4, c.input_channels = 32, c.iters = 2000, c.lr = 1e-3f;
  } else if (name == "udn-small") {
    c.scales = 4, c.down = 16, c.up = 16, c.skip = 4, c.input_channels = 8, c.iters = 1000, c.lr = 1e-2f;
  } else {
    bad_setting("preset", "'" + name + "'", "expected udn-small or udn-paper with the method udn");
  }
  return c;
}

int udn_side(int n, int scales) {
  const int m = 1 << scales;
  return std::max(2 * m, (n + m - 1) / m * m);
}

Udn::Udn(Backend& be, const UdnConfig& cfg, int channels, int h, int w)
    : be_(be), cfg_(cfg), C_(channels), h_(h), w_(w), H_(udn_side(h, cfg.scales)), W_(udn_side(w, cfg.scales)) {
  if (cfg.scales < 1 || cfg.scales > 8) bad_setting("scales", std::to_string(cfg.scales), "must be 1 to 8");
  if (cfg.down < 1 || cfg.up < 1 || cfg.skip < 0 || cfg.input_channels < 1)
    bad_setting("channels", std::to_string(cfg.down) + "/" + std::to_string(cfg.up) + "/" + std::to_string(cfg.skip),
                "down, up and input channels must be at least 1, skip at least 0");
  if (channels < 1 || h < 1 || w < 1) bad_input("udn: an image of " + std::to_string(channels) + " x " + std::to_string(h) + " x " + std::to_string(w));
  g_ = std::make_unique<UdnGraph>(cfg, channels, H_, W_);
  params_count_ = g_->params;
  acts_ = be.alloc(g_->arena);
  grads_ = be.alloc(g_->arena);
  stats_ = be.alloc(std::max<size_t>(1, g_->stats));
  params_ = be.alloc(params_count_);
  pgrad_ = be.alloc(params_count_);
  adam_ = std::make_unique<Adam>(be, params_count_, AdamConfig{double(cfg_.b1), double(cfg_.b2), cfg_.adam_eps});
  scratch_ = be.alloc(std::max<size_t>(1, g_->scratch));
  const size_t img = size_t(C_) * h_ * w_;
  cropped_ = be.alloc(img);
  dcropped_ = be.alloc(img);
  image_buf_ = be.alloc(img);
  image_ = View(*image_buf_);
  reset(cfg.seed);
}

Udn::~Udn() = default;

View Udn::act(int i) { return View(*acts_, g_->t[size_t(i)].off, g_->t[size_t(i)].size()); }
View Udn::grad(int i) { return View(*grads_, g_->goff(i), g_->t[size_t(i)].size()); }

void Udn::reset(uint64_t seed) {
  Rng rng(seed * 0x9E3779B97F4A7C15ull + 0x55d);
  std::vector<float> p(params_count_);
  for (const auto& l : g_->layers) {
    if (l.kind == UdnGraph::Kind::Conv) {
      const float bound = 1.f / std::sqrt(float(l.conv.cin * l.conv.k * l.conv.k));
      for (size_t i = 0; i < l.conv.weights(); ++i) p[l.poff + i] = rng.uniform(-bound, bound);
    } else if (l.kind == UdnGraph::Kind::Bn) {
      std::fill(p.begin() + long(l.poff), p.begin() + long(l.poff + l.bn.channels), 1.f);
    }
  }
  be_.upload(*params_, p.data());
  // The fixed input: uniform on [0, 0.1), as the deep image prior's.
  input0_.resize(g_->t[size_t(g_->input)].size());
  for (auto& v : input0_) v = 0.1f * rng.uniform();
  noise_ = Rng(rng.next());
  adam_->zero();
  step_ = 0;
}

void Udn::forward(bool perturb) {
  input_host_ = input0_;
  if (perturb && cfg_.input_noise > 0)
    for (auto& v : input_host_) v += cfg_.input_noise * noise_.normal();
  be_.upload(act(g_->input), input_host_.data());
  for (const auto& l : g_->layers) {
    switch (l.kind) {
      case UdnGraph::Kind::Conv: be_.conv2d(l.conv, act(l.in), View(*params_, l.poff, l.conv.weights()), act(l.out)); break;
      case UdnGraph::Kind::Bn:
        be_.batch_norm(l.bn, act(l.in), View(*params_, l.poff, 2 * size_t(l.bn.channels)), act(l.out),
                       View(*stats_, l.soff, 3 * size_t(l.bn.channels)));
        break;
      case UdnGraph::Kind::Lrelu: be_.leaky_relu({uint32_t(g_->t[size_t(l.in)].size()), cfg_.slope}, act(l.in), act(l.out)); break;
      case UdnGraph::Kind::Up: be_.upsample2x(l.up, act(l.in), act(l.out)); break;
    }
  }
  const size_t n = size_t(h_) * w_;
  be_.crop({uint32_t(C_), uint32_t(h_), uint32_t(w_), uint32_t(H_), uint32_t(W_)}, act(g_->top), *cropped_);
  for (int c = 0; c < C_; ++c)
    be_.inr_output({uint32_t(n), 1, cfg_.output_scale, 0}, View(*cropped_, c * n, n), View(*image_buf_, c * n, n));
}

void Udn::backward(const View& dimage) {
  const size_t n = size_t(h_) * w_;
  for (int c = 0; c < C_; ++c)
    be_.inr_output_backward({uint32_t(n), 1, cfg_.output_scale, 0}, View(*cropped_, c * n, n), dimage.sub(c * n, n),
                            View(*dcropped_, c * n, n));
  be_.pad({uint32_t(C_), uint32_t(h_), uint32_t(w_), uint32_t(H_), uint32_t(W_)}, *dcropped_, grad(g_->top));
  for (auto l = g_->layers.rbegin(); l != g_->layers.rend(); ++l) {
    switch (l->kind) {
      case UdnGraph::Kind::Conv: {
        const View w(*params_, l->poff, l->conv.weights());
        be_.conv2d_backward_weights(l->conv, grad(l->out), act(l->in), View(*pgrad_, l->poff, l->conv.weights()));
        if (!l->grad_in) break;
        if (l->accumulate) {
          const View s(*scratch_, 0, l->conv.in_size());
          be_.conv2d_backward_data(l->conv, grad(l->out), w, s);
          be_.axpby({uint32_t(l->conv.in_size()), 1.f, 1.f}, s, grad(l->in));
        } else {
          be_.conv2d_backward_data(l->conv, grad(l->out), w, grad(l->in));
        }
        break;
      }
      case UdnGraph::Kind::Bn:  // in place: the input's gradient is the output's memory
        be_.batch_norm_backward(l->bn, act(l->in), View(*stats_, l->soff, 3 * size_t(l->bn.channels)),
                                View(*pgrad_, l->poff, 2 * size_t(l->bn.channels)), grad(l->out));
        break;
      case UdnGraph::Kind::Lrelu: {
        const View d = grad(l->out);
        be_.leaky_relu_backward({uint32_t(d.count), cfg_.slope}, act(l->in), d, d);
        break;
      }
      case UdnGraph::Kind::Up: be_.upsample2x_backward(l->up, grad(l->out), grad(l->in)); break;
    }
  }
}

void Udn::download_parameters(float* p) { be_.download(*params_, p); }
void Udn::upload_parameters(const float* p) { be_.upload(*params_, p); }
void Udn::download_gradient(float* g) { be_.download(*pgrad_, g); }

Udn::State Udn::state() {
  State s;
  s.k = step_;
  s.params.resize(params_count_);
  be_.download(*params_, s.params.data());
  s.adam = adam_->state();
  return s;
}

void Udn::restore(const State& s) {
  be_.upload(*params_, s.params.data());
  adam_->restore(s.adam);
  step_ = s.k;
}

void Udn::adam_step() {
  ++step_;
  adam_->update(step_, *pgrad_, *params_, {{0, params_count_, cfg_.lr}});
}

}  // namespace stinr
