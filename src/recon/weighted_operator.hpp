#pragma once
// W A: an operator followed by a diagonal weight on its range (0 or 1 per value: the
// measurements kept in the loss, say, with saturated pixels at 0). apply y = w .* (A x);
// adjoint x = A^T (w .* y). With w in {0, 1}, 1/2 ||W (A x - y)||^2 = 1/2 ||W A x - W y||^2, so
// any method that fits W A to W y leaves the weighted-out values out of its loss.
#include <memory>
#include <vector>

#include "recon/operator.hpp"

namespace stinr {

class WeightedOperator final : public LinearOperator {
 public:
  // weights: one per value of A's range (frames x channels x H x W). A must outlive this.
  WeightedOperator(LinearOperator& A, const std::vector<float>& weights);
  std::string name() const override { return "weighted " + A_.name(); }
  Shape domain() const override { return A_.domain(); }
  Shape range() const override { return A_.range(); }
  Backend& backend() override { return A_.backend(); }
  const View weights() const { return View(*w_); }

 protected:
  void apply_impl(const View& x, const View& y) override;
  void adjoint_impl(const View& y, const View& x) override;

 private:
  LinearOperator& A_;
  BufferPtr w_, tmp_;
  uint32_t n_;
};

}  // namespace stinr
