// PSNR and SSIM: against scikit-image on a fixed pattern, and against cases with known answers.
#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/metrics.hpp"
#include "helpers.hpp"

using namespace stinr;

namespace {
// The pattern the reference values below were computed on (float32, 40 x 52).
void pattern(std::vector<float>& t, std::vector<float>& r, int h, int w) {
  t.resize(size_t(h) * w);
  r.resize(t.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      t[size_t(y) * w + x] = float(0.5 + 0.4 * std::sin(0.3 * x + 0.2 * y) * std::cos(0.17 * x));
      r[size_t(y) * w + x] = float(std::clamp(double(t[size_t(y) * w + x]) + 0.1 * std::sin(1.3 * x - 0.7 * y), 0.0, 1.0));
    }
}
}  // namespace

TEST_CASE("SSIM and PSNR match scikit-image 0.19.3") {
  // structural_similarity(t, r, gaussian_weights=True, sigma=1.5, use_sample_covariance=False,
  // data_range=1) = 0.7701800956; peak_signal_noise_ratio(t, r, data_range=1) = 23.0100573367.
  std::vector<float> t, r;
  pattern(t, r, 40, 52);
  CHECK(ssim(t.data(), r.data(), 40, 52) == doctest::Approx(0.7701800956).epsilon(1e-6));
  CHECK(psnr(t.data(), r.data(), t.size()) == doctest::Approx(23.0100573367).epsilon(1e-8));
}

TEST_CASE("known answers: identity, an offset, constants, symmetry") {
  std::vector<float> t, r;
  pattern(t, r, 40, 52);
  CHECK(ssim(t.data(), t.data(), 40, 52) == doctest::Approx(1.0));
  CHECK(psnr(t.data(), t.data(), t.size()) == 100.0);  // capped, never Inf
  std::vector<float> off(t);
  for (auto& v : off) v += 0.1f;
  CHECK(psnr(t.data(), off.data(), t.size()) == doctest::Approx(20.0).epsilon(1e-5));
  CHECK(ssim(t.data(), r.data(), 40, 52) == doctest::Approx(ssim(r.data(), t.data(), 40, 52)));
  // Two constant images: SSIM = (2 a b + C1) / (a^2 + b^2 + C1).
  std::vector<float> a(16 * 16, 0.2f), b(16 * 16, 0.6f);
  const double c1 = 1e-4;
  CHECK(ssim(a.data(), b.data(), 16, 16) == doctest::Approx((2 * 0.2 * 0.6 + c1) / (0.04 + 0.36 + c1)).epsilon(1e-6));
  CHECK_THROWS_AS(ssim(a.data(), b.data(), 10, 10), Error);  // smaller than the window
}

TEST_CASE("evaluate: per frame, the global scale fit, clipping and shape checks") {
  Video truth(Shape{3, 1, 24, 24}), half(truth.shape);
  for (size_t i = 0; i < truth.data.size(); ++i) {
    truth.data[i] = float((i * 37) % 101) / 100.f;
    half.data[i] = 0.5f * truth.data[i];
  }
  const VideoMetrics fit = evaluate(truth, half, true);
  CHECK(fit.scale == doctest::Approx(2.0));
  CHECK(fit.frames.size() == 3);
  CHECK(fit.ssim_mean == doctest::Approx(1.0));
  CHECK(fit.psnr_mean > 90);
  const VideoMetrics raw = evaluate(truth, half, false);
  CHECK(raw.scale == 1.0);
  CHECK(raw.psnr_mean < 20);
  CHECK_THROWS_AS(evaluate(truth, Video(Shape{2, 1, 24, 24}), false), Error);
}

TEST_CASE("region PSNR splits static from moving pixels by the truth") {
  // A static square and a square that moves; the reconstruction is exact on the static one and
  // off by 0.1 on the moving one.
  Video truth(Shape{3, 1, 24, 24}), rec(truth.shape);
  for (int f = 0; f < 3; ++f)
    for (int y = 2; y < 8; ++y)
      for (int x = 2; x < 8; ++x) truth.at(f, 0, y, x) = 0.8f;
  for (int f = 0; f < 3; ++f)
    for (int y = 12; y < 16; ++y)
      for (int x = 10 + 3 * f; x < 14 + 3 * f; ++x) truth.at(f, 0, y, x) = 0.6f;
  for (size_t i = 0; i < truth.data.size(); ++i) rec.data[i] = truth.data[i];
  for (int f = 0; f < 3; ++f)
    for (int y = 12; y < 16; ++y)
      for (int x = 10; x < 20; ++x) rec.at(f, 0, y, x) += 0.1f;
  const VideoMetrics m = evaluate(truth, rec, false);
  CHECK(m.static_region.pixels == 36);
  CHECK(m.static_region.psnr == 100.0);
  CHECK(m.moving_region.pixels == 4 * 10);
  CHECK(m.moving_region.psnr == doctest::Approx(20.0).epsilon(1e-3));  // error 0.1 everywhere there
}
