#include "recon/weighted_operator.hpp"

#include "core/error.hpp"

namespace stinr {

WeightedOperator::WeightedOperator(LinearOperator& A, const std::vector<float>& weights)
    : A_(A), n_(uint32_t(A.range().count())) {
  if (weights.size() != A.range().count())
    bad_input("weights: " + std::to_string(weights.size()) + " values for an operator range of " + A.range().str());
  Backend& be = A.backend();
  w_ = be.alloc(weights.size());
  be.upload(*w_, weights.data());
  tmp_ = be.alloc(weights.size());
}

void WeightedOperator::apply_impl(const View& x, const View& y) {
  A_.apply(x, y);
  A_.backend().vmul({n_}, *w_, y);
}

void WeightedOperator::adjoint_impl(const View& y, const View& x) {
  Backend& be = A_.backend();
  be.axpby({n_, 1.f, 0.f}, y, *tmp_);  // tmp = y
  be.vmul({n_}, *w_, *tmp_);
  A_.adjoint(*tmp_, x);
}

}  // namespace stinr
