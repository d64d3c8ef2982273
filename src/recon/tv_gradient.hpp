#pragma once
// The finite differences of space-time TV as a linear operator, for the generic adjoint check:
//   apply    g = L^T(x): (x - x[i+1], x - x[j+1], mu_t (x - x[f+1])) per pixel, zero on the last
//            row, column and frame (fgp_st_dual with no projection and unit steps);
//   adjoint  x = L(g) (fgp_st_primal with b = 0 and lambda = -1: minus the divergence).
// Range: frames x (3 channels) x H x W, the three components of each channel's plane side by
// side, as TvProx's dual holds them. FGP's correctness rests on L being L^T's adjoint (the
// primal and dual halves are two kernels); mu_t = 0 is the 2-D differences.
#include "recon/operator.hpp"

namespace stinr {

class TvGradient final : public LinearOperator {
 public:
  TvGradient(Backend& be, Shape shape, float time_weight);
  std::string name() const override;
  Shape domain() const override { return s_; }
  Shape range() const override { return Shape{s_.frames, 3 * s_.channels, s_.height, s_.width}; }
  Backend& backend() override { return be_; }

 protected:
  void apply_impl(const View& x, const View& y) override;
  void adjoint_impl(const View& y, const View& x) override;

 private:
  Backend& be_;
  Shape s_;
  float mu_t_;
  BufferPtr zeros_;  // 3 x the image size: the dual input of apply, the b of adjoint
};

}  // namespace stinr
