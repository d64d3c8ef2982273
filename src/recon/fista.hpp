#pragma once
// FISTA (Beck & Teboulle 2009, "A fast iterative shrinkage-thresholding algorithm") for
//   min_x 1/2 ||A x - y||^2 + R(x),
// R = tv * TV(x) + indicator(x >= 0) (the TV prox by FGP, recon/tv_prox.hpp: 2-D TV per frame, or
// space-time TV over all the frames of x when `time` is set), or the quadratic
// R = tikhonov/2 ||x||^2 (closed-form prox, used to check against the exact answer).
// Step 1/L with L = ||A||^2 from power iteration. An algorithm object: init in the
// constructor, step(), done(); no I/O (the driver owns the loop, progress and output).
#include <memory>
#include <optional>
#include <vector>

#include "recon/operator.hpp"
#include "recon/tv_prox.hpp"

namespace stinr {

struct FistaConfig {
  enum class Reg { TvNonneg, Tikhonov } reg = Reg::TvNonneg;
  float weight = 0;       // tv (for TvNonneg) or tikhonov; >= 0
  int iterations = 100;   // done() after this many steps
  int prox_iterations = 20;  // FGP iterations per TV prox
  std::optional<TimeTerm> time;  // space-time TV over the domain's frames (TvNonneg only)
  bool prox_warm_start = false;  // each prox starts from the previous prox's dual (TvProxConfig)
  uint64_t seed = 1;      // of the power iteration's start vector
  float step_scale = 1;   // the step is step_scale / L; above 1 FISTA may diverge (tests use it)
};

// Everything step() reads: the iterates, the momentum and the step scale (Fista::state()).
struct FistaState {
  std::vector<float> x, x_prev, z;
  std::vector<float> dual;  // the prox's dual, when it warm-starts from it (else empty)
  double t = 1;
  int k = 0;
  float step_scale = 1;
};

class Fista {
 public:
  // y: the measurement, A's range. The estimate starts at zero.
  Fista(LinearOperator& A, const View& y, const FistaConfig& cfg);
  void step();
  bool done() const { return k_ >= cfg_.iterations; }
  int iteration() const { return k_; }
  View x() const { return View(*x_); }
  // 1/2 ||A x - y||^2 of the current estimate (downloads one image: call it sparingly).
  double data_residual();
  // For the divergence guard (recon/divergence.hpp): a copy of the state (downloads three
  // images), going back to one, and the step size as a multiple of 1/L.
  FistaState state() const;
  void restore(const FistaState& s);
  float step_scale() const { return cfg_.step_scale; }
  void set_step_scale(float s);
  double lipschitz() const { return L_; }

 private:
  LinearOperator& A_;
  Backend& be_;
  View y_;
  FistaConfig cfg_;
  double L_ = 0, t_ = 1;
  int k_ = 0;
  BufferPtr x_, x_prev_, z_, r_, g_;
  std::unique_ptr<TvProx> prox_;
};

}  // namespace stinr
