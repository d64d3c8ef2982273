#pragma once
// A linear operator on backend buffers with declared shapes (SigPy/ODL style): apply computes
// y = A x, adjoint computes x = A^T y. Both overwrite their output. Shapes are checked on
// every call; check/adjoint_check.hpp runs the same adjoint test over every operator.
#include <cstdint>
#include <string>

#include "backend/backend.hpp"
#include "core/video.hpp"

namespace stinr {

class LinearOperator {
 public:
  virtual ~LinearOperator() = default;
  virtual std::string name() const = 0;
  virtual Shape domain() const = 0;
  virtual Shape range() const = 0;
  virtual Backend& backend() = 0;

  void apply(const View& x, const View& y) {
    check(x, domain(), "apply input");
    check(y, range(), "apply output");
    apply_impl(x, y);
  }
  void adjoint(const View& y, const View& x) {
    check(y, range(), "adjoint input");
    check(x, domain(), "adjoint output");
    adjoint_impl(y, x);
  }

 protected:
  virtual void apply_impl(const View& x, const View& y) = 0;
  virtual void adjoint_impl(const View& y, const View& x) = 0;

 private:
  void check(const View& v, const Shape& s, const char* what);
};

// The largest singular value of op, by power iteration on A^T A from a seeded random start
// (FISTA's step, the adjoint check's scale).
double operator_norm(LinearOperator& op, uint64_t seed, int iterations = 30);

}  // namespace stinr
