#pragma once
// The optimiser the INR and the untrained network share: Adam (Kingma & Ba) over groups of one
// flat parameter buffer, each group at its own learning rate, on the backend's adam op; the
// learning rates' exponential decay; and the parameters' moving average (Polyak averaging) as a
// wrapper that owns its copy. Parts in the spirit of tiny-cuda-nn's optimizers (adam.h, with
// exponential_decay.h and ema.h wrapping one): each reports its bytes and hands its state over
// for checkpoints.
#include <cstdint>
#include <vector>

#include "backend/backend.hpp"

namespace stinr {

// The betas in double: the bias corrections 1 / (1 - b^k) are formed in double, the kernel gets
// the betas as floats.
struct AdamConfig {
  double b1 = 0.9, b2 = 0.999;
  float eps = 1e-8f;
};

// A run of parameters [offset, offset + count) updated at learning rate lr.
struct ParamGroup {
  size_t offset = 0, count = 0;
  float lr = 0;
};

// Adam's moments, as a checkpoint holds them.
struct AdamState {
  std::vector<float> m, v;
};

class Adam {
 public:
  Adam(Backend& be, size_t params, const AdamConfig& cfg = {});
  // Step k (1 for the first): each group (in order; empty ones skipped) from its gradient.
  void update(int k, const View& grad, const View& params, const std::vector<ParamGroup>& groups);
  Buffer& m() { return *m_; }
  Buffer& v() { return *v_; }
  // Its own state for checkpoints: the moments read back, and written again (BadInput when
  // their size is not the parameters').
  AdamState state() const;
  void restore(const AdamState& s);
  void zero();  // moments back to 0 (a fresh start)
  const AdamConfig& config() const { return cfg_; }
  size_t bytes() const { return 2 * n_ * sizeof(float); }

 private:
  Backend& be_;
  AdamConfig cfg_;
  size_t n_;
  BufferPtr m_, v_;
};

// The factor a learning rate is multiplied by at step k of `iterations` (k >= 1): exponential
// from 1 at the first step to `factor` at the last.
double exponential_decay(double factor, int k, int iterations);

// An exponential moving average of the parameters, decay min(decay, (1 + k) / (10 + k)) at step
// k (warming up from a short memory), started at the parameters it is given.
class ParameterAverage {
 public:
  ParameterAverage(Backend& be, const View& params, float decay);
  void update(int k, const View& params);  // after step k's update
  BufferPtr& values() { return values_; }  // the average (a caller may swap it in to render)
  std::vector<float> state() const;         // the average read back, for checkpoints
  void restore(const std::vector<float>& s);
  void reset(const std::vector<float>& params);  // the average restarts at these parameters
  size_t bytes() const { return values_ ? values_->size() * sizeof(float) : 0; }

 private:
  Backend& be_;
  float decay_;
  BufferPtr values_;
};

}  // namespace stinr
