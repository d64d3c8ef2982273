// FISTA: with a quadratic regulariser it reaches the closed-form Tikhonov answer; with TV it
// lowers the objective and keeps x >= 0.
#include <cmath>
#include <vector>

#include "core/rng.hpp"
#include "helpers.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/fista.hpp"

using namespace stinr;

TEST_CASE("FISTA with a quadratic regulariser reaches the closed-form Tikhonov solution") {
  const int h = 6, w = 7, n = h * w;
  const double lambda = 0.01;
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    DiffuserModel A(*be, test::random_psf(h, w, 4), 1);
    // Dense A, one column per unit vector, in double.
    std::vector<double> Ad(size_t(n) * n);
    auto e = be->alloc(n), col = be->alloc(n);
    for (int j = 0; j < n; ++j) {
      std::vector<float> u(static_cast<size_t>(n), 0.f), c(static_cast<size_t>(n));
      u[size_t(j)] = 1.f;
      be->upload(*e, u.data());
      A.apply(*e, *col);
      be->download(*col, c.data());
      for (int i = 0; i < n; ++i) Ad[size_t(i) * n + j] = c[size_t(i)];
    }
    Rng rng(9);
    std::vector<float> y(static_cast<size_t>(n));
    for (auto& v : y) v = rng.uniform(0.f, 0.05f);
    // (A^T A + lambda I) x = A^T y
    std::vector<double> M(size_t(n) * n, 0.0), v(size_t(n), 0.0);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        double s = 0;
        for (int k = 0; k < n; ++k) s += Ad[size_t(k) * n + i] * Ad[size_t(k) * n + j];
        M[size_t(i) * n + j] = s + (i == j ? lambda : 0.0);
      }
      for (int k = 0; k < n; ++k) v[size_t(i)] += Ad[size_t(k) * n + i] * y[size_t(k)];
    }
    const std::vector<double> exact = test::dense_solve(M, v, n);

    auto yb = be->alloc(n);
    be->upload(*yb, y.data());
    FistaConfig cfg;
    cfg.reg = FistaConfig::Reg::Tikhonov;
    cfg.weight = float(lambda);
    cfg.iterations = 3000;
    Fista f(A, *yb, cfg);
    while (!f.done()) f.step();
    std::vector<float> x(static_cast<size_t>(n));
    be->download(f.x(), x.data());
    double err = 0, mx = 0;
    for (int i = 0; i < n; ++i) {
      err = std::max(err, std::fabs(x[size_t(i)] - exact[size_t(i)]));
      mx = std::max(mx, std::fabs(exact[size_t(i)]));
    }
    CHECK(err < 1e-3 * mx);
  }
}

TEST_CASE("FISTA-TV lowers the data residual and keeps x >= 0") {
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    const int h = 24, w = 20;
    DiffuserModel A(*be, test::random_psf(h, w, 2), 2);
    Video truth(Shape{2, 1, h, w});
    for (int f = 0; f < 2; ++f)
      for (int y = 6; y < 16; ++y)
        for (int x = 5 + f; x < 12 + f; ++x) truth.at(f, 0, y, x) = 1.f;
    auto xb = be->alloc(truth.data.size()), yb = be->alloc(truth.data.size());
    be->upload(*xb, truth.data.data());
    A.apply(*xb, *yb);
    FistaConfig cfg;
    cfg.weight = 1e-4f;
    cfg.iterations = 60;
    Fista f(A, *yb, cfg);
    f.step();
    const double r1 = f.data_residual();
    while (!f.done()) f.step();
    const double r60 = f.data_residual();
    CHECK(r60 < 0.2 * r1);
    std::vector<float> x(truth.data.size());
    be->download(f.x(), x.data());
    for (float v : x) CHECK(v >= 0.f);
  }
}
