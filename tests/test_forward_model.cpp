// The DiffuserCam forward model against a brute-force linear convolution, its adjoint on every
// backend, and the FFT-size rules that keep VkFFT away from sizes it gets wrong.
#include <cmath>
#include <cstring>

#include "check/adjoint_check.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "core/threads.hpp"
#include "helpers.hpp"
#include "recon/diffuser_model.hpp"
#include "core/fft_size.hpp"

using namespace stinr;

namespace {

Video random_video(Shape s, uint64_t seed, float lo = 0.f) {
  Video v(s);
  Rng rng(seed);
  for (auto& x : v.data) x = rng.uniform(lo, 1.f);
  return v;
}

// y[i] = sum_j h[i - j + centre] x[j], in double, straight from the definition.
Video direct(const Video& psf, const Video& x) {
  const Shape s = x.shape;
  Video y(s);
  const int cy = s.height / 2, cx = s.width / 2;
  for (int f = 0; f < s.frames; ++f)
    for (int c = 0; c < s.channels; ++c)
      for (int iy = 0; iy < s.height; ++iy)
        for (int ix = 0; ix < s.width; ++ix) {
          double acc = 0;
          for (int jy = 0; jy < s.height; ++jy)
            for (int jx = 0; jx < s.width; ++jx) {
              const int hy = iy - jy + cy, hx = ix - jx + cx;
              if (hy < 0 || hx < 0 || hy >= s.height || hx >= s.width) continue;
              acc += double(psf.at(0, c, hy, hx)) * x.at(f, c, jy, jx);
            }
          y.at(f, c, iy, ix) = float(acc);
        }
  return y;
}

Video run_apply(Backend& be, const Video& psf, const Video& x) {
  DiffuserModel A(be, psf, x.shape.frames);
  auto xb = be.alloc(x.data.size()), yb = be.alloc(x.data.size());
  be.upload(*xb, x.data.data());
  A.apply(*xb, *yb);
  Video y(x.shape);
  be.download(*yb, y.data.data());
  return y;
}

}  // namespace

TEST_CASE("forward model equals a direct linear convolution with a centred PSF") {
  for (Backend* be : test::backends())
    for (Shape s : {Shape{1, 1, 1, 1}, Shape{1, 1, 7, 5}, Shape{2, 1, 9, 16}, Shape{1, 3, 12, 10}, Shape{1, 1, 17, 13}}) {
      CAPTURE(be->kind_name());
      CAPTURE(s.str());
      const Video psf = random_video({1, s.channels, s.height, s.width}, 3);
      const Video x = random_video(s, 4);
      const Video y = run_apply(*be, psf, x), ref = direct(psf, x);
      double err = 0, mx = 0;
      for (size_t i = 0; i < y.data.size(); ++i) {
        err = std::max(err, std::fabs(double(y.data[i]) - ref.data[i]));
        mx = std::max(mx, std::fabs(double(ref.data[i])));
      }
      CHECK(err <= 2e-6 * mx);
    }
}

TEST_CASE("a point at the centre reproduces the PSF; a shifted point shifts it") {
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    const Shape s{1, 1, 20, 24};
    const Video psf = random_video({1, 1, 20, 24}, 9);
    Video x(s);
    x.at(0, 0, 10, 12) = 1.f;  // the centre pixel (H/2, W/2)
    Video y = run_apply(*be, psf, x);
    for (size_t i = 0; i < y.data.size(); ++i) CHECK(y.data[i] == doctest::Approx(psf.data[i]).epsilon(1e-5));
    Video x2(s);
    x2.at(0, 0, 12, 15) = 1.f;  // 2 down, 3 right: the pattern moves with it, the rest is cropped
    y = run_apply(*be, psf, x2);
    CHECK(y.at(0, 0, 2 + 5, 3 + 7) == doctest::Approx(psf.at(0, 0, 5, 7)).epsilon(1e-5));
    CHECK(std::fabs(y.at(0, 0, 0, 0)) < 1e-6);  // came from h[-2][-3]: outside the PSF
  }
}

TEST_CASE("adjoint check passes on every backend at tiny, awkward, colour and large sizes") {
  for (Backend* be : test::backends())
    for (Shape s : {Shape{1, 1, 1, 1}, Shape{2, 1, 75, 100}, Shape{1, 3, 31, 47}, Shape{1, 1, 768, 1024}}) {
      CAPTURE(be->kind_name());
      CAPTURE(s.str());
      DiffuserModel A(*be, random_video({1, s.channels, s.height, s.width}, 11), s.frames);
      const AdjointResult r = adjoint_check(A, 21);
      CHECK(r.pass);
      CHECK(r.error <= 1e-6);
    }
}

namespace {
// Adjoint deliberately wrong (it applies A again): the check must notice.
class WrongAdjoint final : public LinearOperator {
 public:
  explicit WrongAdjoint(DiffuserModel& a) : a_(a) {}
  std::string name() const override { return "wrong"; }
  Shape domain() const override { return a_.domain(); }
  Shape range() const override { return a_.range(); }
  Backend& backend() override { return a_.backend(); }

 protected:
  void apply_impl(const View& x, const View& y) override { a_.apply(x, y); }
  void adjoint_impl(const View& y, const View& x) override { a_.apply(y, x); }

 private:
  DiffuserModel& a_;
};
}  // namespace

TEST_CASE("adjoint check rejects a wrong adjoint") {
  DiffuserModel A(test::cpu(), random_video({1, 1, 16, 16}, 5), 1);
  WrongAdjoint W(A);
  const AdjointResult r = adjoint_check(W, 3);
  CHECK_FALSE(r.pass);
  CHECK(r.error > 1e-3);
}

TEST_CASE("operators reject buffers of the wrong size") {
  DiffuserModel A(test::cpu(), random_video({1, 1, 8, 8}, 5), 2);
  auto small = test::cpu().alloc(64), ok = test::cpu().alloc(128);
  CHECK_THROWS_AS(A.apply(*small, *ok), Error);
  CHECK_THROWS_AS(A.adjoint(*ok, *small), Error);
}

TEST_CASE("FFT sizes are even, large enough and 7-smooth") {
  for (int n = 1; n <= 5000; ++n) {
    const int m = fft_size(n);
    REQUIRE(m >= n);
    REQUIRE(m % 2 == 0);
    REQUIRE(largest_prime_factor(m) <= 7);
  }
  CHECK(fft_size(149) == 150);
  CHECK(fft_size(2047) == 2048);
  CHECK(fft_size(1535) == 1536);
  CHECK(largest_prime_factor(68) == 17);
}

TEST_CASE("a VkFFT plan with a prime factor above 13 is refused, not silently zero") {
  Backend* vk = test::vulkan();
  if (!vk) {
    MESSAGE("skipped: no Vulkan device");
    return;
  }
  CHECK_THROWS_AS(vk->make_fft(FftShape{68, 32, 1}), Error);
  CHECK_THROWS_AS(vk->make_fft(FftShape{64, 34, 1}), Error);
  // And every size the forward model picks gives the same nonzero answer on both backends.
  for (Shape s : {Shape{1, 1, 9, 35}, Shape{1, 1, 26, 52}}) {
    CAPTURE(s.str());
    const Video psf = random_video({1, 1, s.height, s.width}, 2), x = random_video(s, 3);
    const Video a = run_apply(*vk, psf, x), b = run_apply(test::cpu(), psf, x);
    double energy = 0, err = 0, mx = 0;
    for (size_t i = 0; i < a.data.size(); ++i) {
      energy += double(a.data[i]) * a.data[i];
      err = std::max(err, std::fabs(double(a.data[i]) - b.data[i]));
      mx = std::max(mx, std::fabs(double(b.data[i])));
    }
    CHECK(energy > 0);
    CHECK(err < 2e-5 * mx);
  }
}

TEST_CASE("bad PSFs are rejected with a message") {
  CHECK_THROWS_AS(DiffuserModel(test::cpu(), Video(Shape{2, 1, 4, 4}), 1), Error);
  CHECK_THROWS_AS(DiffuserModel(test::cpu(), Video(Shape{1, 2, 4, 4}), 1), Error);
  CHECK_THROWS_AS(DiffuserModel(test::cpu(), Video(Shape{1, 1, 4, 4}), 0), Error);
  Video nan(Shape{1, 1, 4, 4});
  nan.data[3] = std::nanf("");
  CHECK_THROWS_AS(DiffuserModel(test::cpu(), nan, 1), Error);
}

TEST_CASE("the CPU backend gives the same bits threaded and serial") {
  // A parallel_for nested inside another runs serially on its thread: run the forward model
  // once normally (threaded) and once from inside a parallel region, then compare bit for bit.
  const Shape s{2, 3, 40, 52};
  const Video psf = random_video({1, 3, 40, 52}, 8), x = random_video(s, 9);
  const Video threaded = run_apply(test::cpu(), psf, x);
  Video serial;
  parallel_for(2, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i)
      if (i == 0) serial = run_apply(test::cpu(), psf, x);
  });
  REQUIRE(serial.data.size() == threaded.data.size());
  CHECK(std::memcmp(serial.data.data(), threaded.data.data(), serial.data.size() * sizeof(float)) == 0);
}
