// The INR's sinusoidal encoding: accurate against double-precision sin/cos at every level a
// user can ask for, and its backward kernel matches finite differences on both backends.
#include <algorithm>
#include <cmath>
#include <vector>

#include "check/gradient_check.hpp"
#include "core/rng.hpp"
#include "cpu_ref/ops.hpp"
#include "helpers.hpp"

using namespace stinr;

TEST_CASE("encode is within 2 float ULP of sin and cos at every level up to 2^20") {
  const EncodeParams p{4096, 1, 21};
  Rng rng(3);
  std::vector<float> x(p.n), out(size_t(p.n) * p.width());
  for (auto& v : x) v = rng.uniform(-1.f, 1.f);
  x[0] = 0.f, x[1] = 1.f, x[2] = -1.f, x[3] = 0.5f, x[4] = 0.25f;  // the quadrant edges
  cpu_ref::encode(p, x.data(), out.data());
  double worst = 0;
  for (uint32_t i = 0; i < p.n; ++i) {
    CHECK(out[size_t(i) * p.width()] == x[i]);
    for (uint32_t k = 0; k < p.levels; ++k) {
      // The exact value for the float input: 2^k pi x in double is exact up to pi's rounding,
      // so reduce in turns (x 2^(k-1) is exact) before multiplying by 2 pi.
      const double u = std::ldexp(double(x[i]), int(k) - 1), r = u - std::floor(u);
      const double s = std::sin(2 * M_PI * r), c = std::cos(2 * M_PI * r);
      worst = std::max({worst, std::fabs(double(out[size_t(i) * p.width() + 1 + 2 * k]) - s),
                        std::fabs(double(out[size_t(i) * p.width() + 2 + 2 * k]) - c)});
    }
  }
  CHECK(worst < 2e-7);  // measured 8.7e-8, 1.5 ULP of 1
  MESSAGE("encode: worst absolute error " << worst);
}

TEST_CASE("encode_backward matches fourth-order finite differences on every backend") {
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    for (const GradientResult& r : gradient_checks(*be, 1)) {
      CAPTURE(r.variant);
      CHECK(r.error <= r.tolerance);
    }
  }
}
