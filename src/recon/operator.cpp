#include "recon/operator.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr {

void LinearOperator::check(const View& v, const Shape& s, const char* what) {
  if (!v.buf || v.count != s.count())
    bad_input(name() + ": " + what + " holds " + std::to_string(v.count) + " floats, shape " + s.str() +
              " needs " + std::to_string(s.count()));
}

namespace {
double squared_norm(const std::vector<float>& a) {
  double s = 0;
  for (float v : a) s += double(v) * double(v);
  return s;
}
}  // namespace

double operator_norm(LinearOperator& op, uint64_t seed, int iterations) {
  Backend& be = op.backend();
  const size_t n = op.domain().count(), m = op.range().count();
  auto x = be.alloc(n), y = be.alloc(m);
  std::vector<float> h(n);
  Rng rng(seed);
  for (auto& v : h) v = rng.uniform(-1.f, 1.f);
  double sigma = 0;
  for (int it = 0; it < iterations; ++it) {
    const double nrm = std::sqrt(squared_norm(h));
    if (nrm == 0) return 0;
    for (auto& v : h) v = float(v / nrm);
    be.upload(*x, h.data());
    op.apply(*x, *y);
    op.adjoint(*y, *x);
    be.download(*x, h.data());
    sigma = std::sqrt(std::sqrt(squared_norm(h)));  // ||A^T A v|| -> sigma^2 for the top vector
  }
  return sigma;
}

}  // namespace stinr
