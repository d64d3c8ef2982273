#pragma once
// The untrained deep network (UDN, issue 13): the deep image prior's "skip" encoder-decoder
// (Ulyanov et al.), fitted to one measurement through the DiffuserCam forward model as in
// Monakhova et al.'s untrained networks for lensless imaging. No training data: a fixed random
// input, perturbed each step, goes through the network, and Adam fits its weights.
//
// The network at scale i (0 = full size, each next one half of it), from the input X_i:
//   skip:   conv 1x1 (X_i -> skip)  BN  LReLU                       \  concatenated
//   deeper: conv 3x3 stride 2 (X_i -> down)  BN  LReLU               |  (skip first)
//           conv 3x3 (down -> down)  BN  LReLU  = X_{i+1}            |
//           the scales below (or nothing at the last), upsample x2   /
//   then    BN  conv 3x3 (-> up)  BN  LReLU  conv 1x1 (up -> up)  BN  LReLU
// and at the top a conv 1x1 (up -> channels) and the sigmoid-shaped output of the INR
// (inr_output kind 0: scale (1/2 + x / (2 sqrt(1 + x^2))), exact on lavapipe, where the
// logistic's exp would not be). BN uses each image's own statistics (batch of one).
//
// Concatenation is a layout, not a kernel: the skip branch and the upsampling write their
// halves of one buffer, and the gradient splits the same way. Every tensor and its gradient
// live in two arenas with one layout; batch normalisation and LeakyReLU run their backward
// passes in place, so a layer's input gradient is its output gradient's memory.
//
// The network works on a plane of udn_side(h) x udn_side(w) (a multiple of 2^scales) and its
// output is cropped to h x w at the top left; the rest of the plane is free. No I/O.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "optim/adam.hpp"
#include "core/rng.hpp"

namespace stinr {

struct UdnConfig {
  std::string preset = "udn-small";
  int scales = 4;
  int down = 16, up = 16, skip = 4;  // channels at every scale
  int input_channels = 8;
  float input_noise = 0.05f;  // std of the Gaussian added to the fixed input at each step
  float slope = 0.2f;         // LeakyReLU
  float bn_eps = 1e-5f;
  float lr = 1e-2f, b1 = 0.9f, b2 = 0.999f, adam_eps = 1e-8f;
  int iters = 1000;           // Adam steps per frame
  bool warm_start = false;    // each frame after the first goes on from the previous frame's weights and Adam state
  // Stop a frame once its data residual reaches the noise's expected share of it (Morozov's
  // discrepancy principle), before the network fits the noise itself (pipeline/udn_run.hpp).
  // Off by default: measured, it gained PSNR and lost SSIM (docs/baselines.md).
  bool noise_stop = false;
  float output_scale = 1;     // the output activation's maximum
  uint64_t seed = 1;
};

// The presets: udn-paper (the UDN work's network: 5 scales of 128 channels, 4 skip channels, a
// 32-channel input, Adam at 1e-3 for 2000 steps a frame) and udn-small (4 scales of 16, an
// 8-channel input, Adam at 1e-2 for 1000 steps: about 3.5 minutes for 10 frames of 64 x 64 on
// 2 CPU cores; docs/baselines.md has how its settings were chosen).
const std::vector<std::string>& udn_presets();
UdnConfig udn_preset(const std::string& name);  // BadInput (SettingError "preset") when unknown

// A side of the working plane: n rounded up to a multiple of 2^scales, at least 2^(scales + 1)
// (the coarsest scale's 3x3 convolutions reflect, which needs two rows).
int udn_side(int n, int scales);

struct UdnGraph;

class Udn {
 public:
  // The network for images of `channels` x h x w; weights initialised from cfg.seed.
  Udn(Backend& be, const UdnConfig& cfg, int channels, int h, int w);
  ~Udn();

  // Fresh weights (PyTorch's default initialisation: U(+-1/sqrt(fan in)) for convolutions,
  // gamma 1 and beta 0 for BN) and a fresh input from `seed`; Adam's moments and step count zeroed.
  void reset(uint64_t seed);

  // The image (channels x h x w) from the input perturbed by the next draw of the noise
  // (perturb = false: the fixed input itself, for the final image).
  void forward(bool perturb = true);
  const View& image() const { return image_; }
  // The parameters' gradient from dL/dimage (channels x h x w, read only) for the last forward().
  void backward(const View& dimage);
  // One Adam step with the gradient of the last backward().
  void adam_step();

  // The parameters (each layer's, in forward order) and their last gradient, to and from the host.
  void download_parameters(float* p);
  void upload_parameters(const float* p);
  void download_gradient(float* g);
  // Everything a step changes (parameters, Adam's moments and step count), for the divergence
  // guard's rollbacks; and the learning rate a rollback halves.
  struct State {
    int k = 0;
    std::vector<float> params;
    AdamState adam;  // the optimiser's own (Adam::state)
  };
  State state();
  void restore(const State& s);
  void set_lr(float lr) { cfg_.lr = lr; }
  float lr() const { return cfg_.lr; }

  size_t parameter_count() const { return params_count_; }
  int steps() const { return step_; }
  int width() const { return W_; }
  int height() const { return H_; }

 private:
  View act(int t);
  View grad(int t);

  Backend& be_;
  UdnConfig cfg_;
  int C_, h_, w_, H_, W_;
  std::unique_ptr<UdnGraph> g_;  // the layers and the arenas' layout (udn.cpp)
  size_t params_count_ = 0;
  BufferPtr acts_, grads_, stats_, params_, pgrad_, scratch_, cropped_, dcropped_, image_buf_;
  std::unique_ptr<Adam> adam_;  // the optimiser the INR shares (optim/adam.hpp)
  View image_;
  std::vector<float> input0_, input_host_;
  Rng noise_{0};
  int step_ = 0;
};

}  // namespace stinr
