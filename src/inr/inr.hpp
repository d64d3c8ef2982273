#pragma once
// The space-time INR (Chien et al.): a Motion MLP maps (x, y, gamma(t)) to a displacement
// (dx, dy); an Object MLP maps gamma(x + dx, y + dy) to the colour there; both are trained
// with Adam, through the DiffuserCam forward model, against the measurements. An algorithm
// object: no I/O. Everything runs through backend ops (encode, mlp_*, inr_output, adam, the
// forward model), so a step never returns to the host; the loss is read back only when asked.
//
// Coordinates: pixel centres x = (2 j + 1) / W - 1, y = (2 i + 1) / H - 1, both in (-1, 1);
// frame i of F at t = 2 i / (F - 1) - 1 (0 for one frame). gamma is the sinusoidal encoding
// of EncodeParams (src/ops/op_params.hpp).
//
// A step takes the next B frames of a shuffled order (a new order each epoch, seeded) and, all B
// at once (B x N points through the MLPs, one batched FFT; InrConfig::batched_step): renders
// them, applies the forward model, forms the gradient (2 / M) A^T (A img - y) of the mean
// squared error over the M measurement values of the batch, back-propagates through the output
// activation, the Object MLP, its encoding, the warp and the Motion MLP, and accumulates each
// frame's weight-gradient sum in frame order (the same sums, so the same bits, as frame by
// frame); then one Adam update per MLP (and one for the grids' tables). Activations are kept for
// the B frames.
#include <memory>
#include <string>
#include <vector>

#include "backend/backend.hpp"
#include "core/video.hpp"
#include "inr/encoding.hpp"
#include "inr/mlp.hpp"
#include "optim/adam.hpp"
#include "inr/output_range.hpp"  // the driver widens the output ceiling with these
#include "recon/diffuser_model.hpp"

namespace stinr {

// The largest frame the INR takes: the 2-D dispatch of the MLP kernels (4 points per workgroup
// row, 65535 rows).
constexpr uint32_t kInrMaxPixels = 65535u * 4u;
// The smallest frame side the INR's driver takes (its tracked-point grid is 8 x 8).
constexpr int kInrMinSide = 8;

// A hash-grid encoding (HashEncodeParams, Mueller et al. 2022) in place of the sinusoidal one:
// `levels` resolutions from `base` cells a side growing by `growth`, `features` floats per
// level, tables of at most 2^log2_size entries (dense where a level's grid fits). levels = 0:
// the sinusoidal encoding.
struct GridConfig {
  int levels = 0, features = 2, log2_size = 16, base = 4;
  float growth = 1.5f;
  bool on() const { return levels > 0; }
  int finest() const;  // cells a side at the finest level
};
// The grid whose finest level has about `finest` cells a side: levels from min(4, finest) cells
// growing by at most 1.5 (the fast preset's; the plan picks `finest` from the noise level).
GridConfig grid_to(int finest);

struct InrConfig {
  bool motion = true;                         // false: no Motion MLP, one object for every frame
                                              // (a static scene: the plan's choice, src/plan)
  int motion_width = 64, motion_depth = 2;    // hidden layers of the Motion MLP
  int object_width = 256, object_depth = 8;   // hidden layers of the Object MLP
  int enc_levels = 3;                         // spatial levels: frequencies 2^k pi, k < levels (max 4 cycles)
  int t_levels = 4;                           // temporal levels
  int motion_xy_levels = 2;                   // levels of the Motion MLP's (x, y) encoding (0: raw x, y, as
                                              // the paper; 2 measured better: docs/inr.md)
  int frames_per_step = 2;                    // B
  int iterations = 1000;                      // steps
  float lr_object = 3e-3f, lr_motion = 1e-2f; // Adam learning rates at step 0 (measured: docs/inr.md)
  float lr_decay = 0.1f;                      // factor reached at the last step (exponential)
  AdamConfig adam;                            // Adam's betas and epsilon (0.9, 0.999, 1e-8)
  float ema = 0;                              // > 0: render with an exponential moving average of
                                              // the parameters, decay min(ema, (1 + k) / (10 + k))
                                              // at step k (Polyak averaging); 0: the last step's
  float coarse_to_fine = 0;                   // fraction of the steps over which the spatial levels
                                              // switch on one by one (0: all from the start)
  float output_scale = 1;                     // the output activation's scale
  InrOutputKind output_kind = kOutputSigmoid;  // sigmoid-shaped, ReLU or squareplus (InrOutputParams)
  uint64_t seed = 1;
  // Priors (0: off). tv: mu of FISTA-TV's 1/2 ||A x - y||^2 + mu TV(x) on every rendered frame,
  // in the same units, so the loss's gradient is (2 / M) (A^T r + mu dTV/dx); its TV is smoothed
  // with eps = kTvEps x output_scale (tv_grad). motion_l2: lambda of lambda x mean |(dx, dy)|^2
  // over a step's points, in the INR's coordinates (both in (-1, 1)), added to the loss.
  // motion_tv: mu_t of mu_t x sum over a step's consecutive frames (f, f + 1) and pixels of
  // sqrt(|x'_{f+1} - x'_f|^2 + eps_t^2) / the step's points, the warped points' smoothed TV in
  // time (motion_tv_grad), with eps_t = motion_tv_eps in the same coordinates: still parts pay
  // for any movement, moving parts their speed (not its square, as motion_l2).
  // motion_gate: a static/dynamic split. > 0: the displacement is g(x, y) (dx, dy), a gate
  // g = s(a) in (0, 1) per axis (s the sigmoid-shaped output map, InrOutputParams kind 0) of
  // logits a(x, y) interpolated bilinearly on a coarse grid (gate_grid_params: cells of about
  // kGateCellPx pixels; its vertices start at kGateInit) times the Motion MLP's output, and the loss
  // gains motion_gate x the mean gate over pixels and axes (a sparsity prior: a part moves only
  // where the data pay for it, and is exactly still elsewhere); motion_l2 then weighs the
  // Motion MLP's raw (dx, dy), which pins the scale between gate and field. lr_gate: the logits'
  // Adam learning rate. gate_delay: the sparsity prior is off for this fraction of the steps,
  // then ramps up linearly over as many (the gate's gradient is d x dL/dx', 0 while the field is:
  // a prior from step 0 closes every gate before any motion is learned). Not with motion_tv.
  float tv = 0;
  float motion_l2 = 0;
  float motion_tv = 0, motion_tv_eps = 0.01f;
  float motion_gate = 0, lr_gate = 3e-2f, gate_delay = 0.3f;
  GridConfig object_grid;                     // on: the Object MLP's input is this grid's features at x'
  GridConfig motion_grid;                     // on: the Motion MLP's input is this grid's features at (x, y, t)
  float lr_grid = 1e-2f;                      // Adam's learning rate for the grids' tables
  bool batched_step = true;                   // a step's frames through the MLPs and the forward model
                                              // together (B x N points, one batched FFT); false:
                                              // frame by frame. Both give the same bits (tested)
  bool fused_mlp = true;                      // mlp_fused_forward / _backward where the widths allow
                                              // (<= kMlpFusedMaxWidth), else a kernel per layer;
                                              // both give the same bits
  bool half_storage = false;                  // --precision fp16: the MLPs' weights (a half copy
                                              // of the fp32 parameters, made before each forward
                                              // pass) and hidden activations stored as halves;
                                              // inputs, outputs, gradients, sums and Adam in fp32.
                                              // Needs even hidden widths
};

// The TV prior's smoothing, relative to the output's scale: near-TV (edges kept) and smooth
// enough for Adam.
constexpr float kTvEps = 0.01f;
// The motion gate's logits at step 0: s(3) = 0.974, every part free to move from the start.
constexpr float kGateInit = 3.f;
// The motion gate's cells, in pixels on the frame's longer side: coarse enough that a region's
// evidence, not one pixel's noise, opens or closes it.
constexpr double kGateCellPx = 8;
// The gate's grid (one dense level, features x and y) for n points of frames of shape s.
HashEncodeParams gate_grid_params(const Shape& s, uint32_t n);

// Named presets: "paper" (Motion 2 x 64, Object 8 x 256), "medium" (2 x 64, 4 x 128), "small"
// (2 x 32, 4 x 64), "tiny" (2 x 16, 2 x 32, for tests) and "fast" (a hash grid of finest level
// 16 cells, whose finest level the plan sets, into an Object MLP of 2 x 64; Motion 2 x 32; up to
// 2000 steps, which its driver stops on a held-out loss).
// Throws BadInput for another name.
InrConfig inr_preset(const std::string& name);

// The widths of the MLPs' inputs (the encodings' outputs) and the grids' tables, in floats.
uint32_t motion_input_width(const InrConfig& cfg);
uint32_t object_input_width(const InrConfig& cfg);
// The grid's kernel parameters for n points of `dims` coordinates at coarse-to-fine level alpha.
HashEncodeParams grid_params(const GridConfig& g, uint32_t n, uint32_t dims, float alpha = 1e30f);
size_t grid_floats(const InrConfig& cfg);


// Everything a step depends on besides the inputs and the config: enough to roll back, or to
// resume bit-identically from a checkpoint. Parameters and Adam moments are the flat buffers
// (the Motion MLP's layers, then the Object MLP's; W then b each).
struct InrState {
  int k = 0;
  uint64_t shuffle_state = 0;
  std::vector<int> order, last_batch;
  uint64_t order_pos = 0;
  float lr_scale = 1;
  std::vector<float> params;  // the parameter store's own
  AdamState adam;             // the optimiser's (Adam::state)
  std::vector<float> ema;     // the parameter average's (ParameterAverage::state); empty when InrConfig::ema == 0
};

// Bytes of backend buffers an Inr of this config holds at its peak for frames of `meas`
// (parameters, gradient, Adam state and average, activations and their gradients for a step's
// frames, the measurements, the forward models' padded buffers): what its parts allocate when
// built, stepped and rendered on a backend that runs nothing and counts (CountingBackend), so
// nothing is kept in step by hand. Checked before it runs (fit_memory_budget). Not counted:
// host copies of the video and the device's own work space (VkFFT's); hence the budget's 10%.
// The count takes the fused MLP buffers where the config asks for them; a device whose buffer
// range refuses them falls back to a buffer per layer (Mlp::plan), which holds about as much
// or less (two layer gradients to alternate between instead of one per layer).
size_t inr_memory_bytes(const Shape& meas, const InrConfig& cfg);
// The floats of backend buffers an Inr built on these inputs holds at its peak over a step, a
// loss and a render, counted on a CountingBackend: what inr_memory_bytes adds up.
size_t inr_counted_floats(const Video& psf, const Video& meas, const InrConfig& cfg);

// The config's values and the frames' size checked (BadInput naming the value): what Inr's
// constructor refuses before it allocates.
void check_inr_config(const InrConfig& cfg, const Shape& meas, const Shape& psf);

class Inr {
 public:
  // psf: one frame (1 or 3 channels); meas: F frames, normalised by the caller.
  // weights: empty, or 0/1 per measurement value (meas's shape): values at 0 (saturated pixels)
  // are left out of the loss and its gradient.
  Inr(Backend& be, const Video& psf, const Video& meas, const InrConfig& cfg, const Video& weights = {});
  void step();
  bool done() const { return k_ >= cfg_.iterations; }
  int iteration() const { return k_; }
  // The mean squared error of the last step's batch (downloads its residuals on the next
  // step when asked before it: call it every few steps).
  double loss();
  // A loss of the last step's batch (as loss() returns it) relative to the energy of that
  // batch's measurements (w y, per value): comparable between batches of bright and dark frames.
  double relative(double loss) const;
  size_t parameters() const { return n_params_; }
  // Renders every frame (frames x channels x H x W), with the averaged parameters when
  // InrConfig::ema > 0 (displacement() too).
  Video render();
  // The displacement (dx, dy) at points (x, y) in the INR's coordinates, at time t of frame
  // `frame`: 2 floats per point (the Motion MLP's, times the motion gate where there is one).
  std::vector<float> displacement(const std::vector<float>& xy, int frame);
  const InrConfig& config() const { return cfg_; }
  // Whether both MLPs run on the fused kernels (InrConfig::fused_mlp, and the layers and the
  // device's buffer range allow it).
  bool fused() const { return (!cfg_.motion || motion_.fused()) && object_.fused(); }

  // For the gradient checks: the mean squared error over `frames` (with the priors: (sum r^2 +
  // 2 tv sum TV) / values + (motion_l2 sum |d|^2 + motion_tv sum TVt) / points, the loss
  // gradient() differentiates; TVt over consecutive frames of `frames`), its gradient with respect
  // to every parameter (accumulated in frame order into the gradient buffer), and the
  // parameters themselves (the Motion MLP's layers, then the Object MLP's; W then b each).
  double batch_loss(const std::vector<int>& frames);
  void gradient(const std::vector<int>& frames);
  // Held-out measurements: a 0/1 mask of the measurements' shape (1: held out; give them weight
  // 0 in the training weights), and the mean squared error over them, every frame rendered
  // with the parameters render() uses. The stop test of run_inr's validation.
  void set_holdout(const Video& mask);
  double holdout_loss();
  std::vector<float> parameter_values() const;
  // The parameters render() uses: the average with InrConfig::ema, else parameter_values().
  std::vector<float> rendered_values() const;
  std::vector<float> gradient_values() const;
  void set_parameter_values(const std::vector<float>& p);  // and their average (ema)
  size_t motion_parameters() const { return n_motion_params_; }
  // The grids' tables follow both MLPs in the parameter buffer (motion's, then object's), then
  // the motion gate's grid of logits (InrConfig::motion_gate; none without it).
  size_t grid_offset() const { return grid_offset_; }
  size_t gate_offset() const { return gate_offset_; }

  // The optimiser's whole state (downloads), and its restoration (the same config and inputs).
  InrState state() const;
  void restore(const InrState& s);
  // Both learning rates are multiplied by this from the next step on (the divergence guard).
  void set_lr_scale(float s) { lr_scale_ = s; }
  float lr_scale() const { return lr_scale_; }

 private:
  void layout_parameters();
  void allocate(const Video& psf, const Video& meas, const Video& weights);
  void allocate_data(const Video& meas, const Video& weights);
  void allocate_points();
  void allocate_networks();
  void allocate_encodings();
  Mlp::Scratch scratch() const { return {din_.get(), delta_a_.get(), delta_b_.get()}; }
  // Renders frames (at most B_) into img_ (frame after frame), all activations kept.
  void render_batch(const std::vector<int>& frames);
  void render_frame(int frame) { render_batch({frame}); }
  // From dL/d(Object MLP output) of nb rendered frames: the weight gradients (each frame's sum
  // added in frame order; the first written unless accumulate) and the grids' accumulators;
  // they are frames [b0, b0 + nb) of a step of `frames` (the motion-TV prior couples them).
  void backward_batch(uint32_t nb, bool accumulate, size_t b0, size_t frames);
  // The Motion MLP's input for per_frame points of each frame, at coords (nb x per_frame x 2).
  void build_motion_input(const std::vector<int>& frames, uint32_t per_frame, const View& coords, const View& motion_in);
  // dL/d(x') += 2 motion_l2 / step_points_ (x' - x): the motion prior's gradient at n points;
  // then the motion-TV prior's, for the step's frames [b0, b0 + nb): from x' there when they
  // are the whole step, else from gxp_ (motion_tv_batch, before the step's first chunk).
  void add_motion_prior(uint32_t n, size_t b0, uint32_t nb, size_t frames);
  // The motion-TV prior's gradient for a step whose frames go through the MLPs in several
  // chunks: every frame's x' (one Motion MLP pass each) into xpb_, the gradient into gxp_.
  void motion_tv_batch(const std::vector<int>& batch);
  void motion_tv_buffers(size_t frames);  // xpb_ and gxp_ for a step of `frames`, zeroed
  MotionTvGradParams motion_tv_params(uint32_t frames) const;
  uint32_t step_points_ = 1;  // points of the step being differentiated (the prior's mean)
  DiffuserModel& model(size_t frames);  // the forward model for 1 or B_ frames
  float frame_time(int f) const;
  float alpha() const;  // the coarse-to-fine level of step k_
  std::vector<float> get(const Buffer& b) const;
  template <class F> auto with_averaged(F&& f);  // f() with the averaged parameters in place

  Backend& be_;
  InrConfig cfg_;
  Shape shape_;
  uint32_t N_;  // pixels per frame
  uint32_t B_;  // frames held at once (InrConfig::batched_step: a step's; else 1)
  // Parameters, gradient and the weights' half copy (half_storage), one flat layout: the Motion
  // MLP's layers, the Object MLP's, the grids' tables, the gate's logits.
  ParamBuffers store_;
  Mlp motion_, object_;
  size_t n_params_ = 0, n_motion_params_ = 0;
  size_t grid_offset_ = 0, motion_grid_offset_ = 0, object_grid_offset_ = 0, gate_offset_ = 0;
  // The motion gate (InrConfig::motion_gate): its logits and values at the pixels (ga_, gv_:
  // 2 N), the Motion MLP's raw output for the frames held (dm_, 2 N a frame: the gate's gradient
  // needs it), the gate's gradient summed over a step's frames (gacc_), scratch (gs_) and the
  // table's fixed-point gradient (gate_acc_).
  BufferPtr ga_, gv_, dm_, gacc_, gs_, gate_acc_;
  bool gated() const { return cfg_.motion && cfg_.motion_gate > 0; }
  View gate_table() const;
  void gate_values(const View& xy, uint32_t n); // ga_ and gv_ at n points (at most N_) from the table
  void gate_forward(uint32_t nb);              // x' = x + g (dx, dy) for nb frames, from the raw output
  void gate_backward(uint32_t nb);             // dL/dx' to dL/d(dx, dy), the gate's share into gacc_
  void gate_finalize();                        // the sparsity prior, then the logits' gradient
  float gate_weight() const;                   // the sparsity prior's weight at step k_ (gate_delay)
  std::unique_ptr<Encoding> object_enc_;       // of x' (sinusoidal or a grid)
  std::unique_ptr<Encoding> motion_grid_enc_;  // of (x, y, t), when the Motion MLP has a grid
  BufferPtr grid_acc_, xyt_;  // the tables' fixed-point gradient; (x, y, t) rows for a motion grid
  void encode_object(uint32_t n, const View& xp); // x' to the Object MLP's input
  uint32_t motion_in_width_, object_in_width_;
  std::unique_ptr<DiffuserModel> A_, A_batch_;  // one frame; B_ frames
  std::unique_ptr<Adam> adam_;             // the optimiser over every part's parameters
  std::unique_ptr<ParameterAverage> avg_;  // InrConfig::ema > 0: the parameters render() uses
  double residual_energy(const std::vector<int>& frames, Buffer* mask, double* tv = nullptr, double* motion = nullptr,
                         double* motion_tv = nullptr);
  BufferPtr weights_;  // null: every value counts
  std::vector<double> frame_energy_;  // sum of (w y)^2 per frame, for relative()
  BufferPtr holdout_;  // null: none held out
  double holdout_count_ = 0;
  BufferPtr meas_, grid_, ones_, tbuf_, motion_in_;
  BufferPtr object_in_, img_, resid_, gimg_, delta_a_, delta_b_, din_;
  BufferPtr xpb_, gxp_;  // the motion-TV prior across chunks: a step's x' and its gradient
  std::vector<int> order_;
  size_t order_pos_ = 0;
  std::vector<int> last_batch_;
  int k_ = 0;
  uint64_t shuffle_state_;
  float lr_scale_ = 1;
};

}  // namespace stinr
