// Motion fields: inverting a displacement, the reference field of a canonical one, point tracks,
// the endpoint error; and the simulator's true motion, checked by warping frame 0 onto frame f.
#include <cmath>

#include "helpers.hpp"
#include "inr/motion_field.hpp"
#include "sim/scenes.hpp"

using namespace stinr;

namespace {
// A canonical field of a rigid motion per frame: frame f shows the object at p + d_f(p), where
// d_f is a rotation by a_f about the centre plus a shift s_f.
Video rigid_canonical(int F, int H, int W) {
  Video v(Shape{F, 2, H, W});
  for (int f = 0; f < F; ++f) {
    const double a = 0.05 * f, sx = 1.5 * f, sy = -0.7 * f, c = std::cos(a), s = std::sin(a);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const double px = x + 0.5 - W / 2.0, py = y + 0.5 - H / 2.0;
        v.at(f, 0, y, x) = float(c * px - s * py + sx - px);
        v.at(f, 1, y, x) = float(s * px + c * py + sy - py);
      }
  }
  return v;
}
}  // namespace

TEST_CASE("invert_displacement solves q + d(q) = c for a smooth field") {
  const Video v = rigid_canonical(3, 40, 50);
  for (float cx : {12.5f, 25.f, 31.2f})
    for (float cy : {10.5f, 20.f, 27.7f}) {
      float qx, qy, dx, dy;
      invert_displacement(v.plane(2, 0), v.plane(2, 1), 40, 50, cx, cy, qx, qy);
      sample_displacement(v.plane(2, 0), v.plane(2, 1), 40, 50, qx, qy, dx, dy);
      CHECK(std::fabs(qx + dx - cx) < 1e-3f);
      CHECK(std::fabs(qy + dy - cy) < 1e-3f);
    }
}

TEST_CASE("invert_displacement also inverts object coordinates at a larger scale (where q <- c - d(q) diverges)") {
  // Canonical coordinates 2.5x frame 0's pixels: d(p) = 1.5 (p - centre), |grad d| = 1.5.
  const int H = 40, W = 50;
  Video v(Shape{1, 2, H, W});
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) v.at(0, 0, y, x) = float(1.5 * (x + 0.5 - 25)), v.at(0, 1, y, x) = float(1.5 * (y + 0.5 - 20));
  float qx, qy;
  invert_displacement(v.plane(0, 0), v.plane(0, 1), H, W, 25.f + 2.5f * 6.f, 20.f - 2.5f * 4.f, qx, qy);
  CHECK(qx == doctest::Approx(31.f).epsilon(1e-4));
  CHECK(qy == doctest::Approx(16.f).epsilon(1e-4));
}

TEST_CASE("reference_field and track_points agree with the rigid motion they came from") {
  const int F = 4, H = 40, W = 50;
  const Video canon = rigid_canonical(F, H, W);
  const Video ref = reference_field(canon, 0);
  // Frame f's point p is where c = p + d_f(p) lies in frame 0: q = R(-a0)(c - s0) with a0 = s0 = 0.
  double worst = 0;
  for (int f = 0; f < F; ++f)
    for (int y = 8; y < H - 8; y += 3)
      for (int x = 8; x < W - 8; x += 3) {
        const double qx = x + 0.5 + canon.at(f, 0, y, x), qy = y + 0.5 + canon.at(f, 1, y, x);
        worst = std::max(worst, std::hypot(x + 0.5 + ref.at(f, 0, y, x) - qx, y + 0.5 + ref.at(f, 1, y, x) - qy));
      }
  CHECK(worst < 1e-3);
  for (size_t i = 0; i < size_t(H) * W; ++i) CHECK(ref.plane(0, 0)[i] == 0.f);
  // Tracks: the point frame 0 shows at p appears in frame f where frame f's field sends it back to p.
  const std::vector<float> xy = {20.5f, 15.5f, 30.f, 22.f};
  const auto tr = track_points(canon, 0, xy);
  REQUIRE(tr.size() == size_t(F));
  for (int f = 1; f < F; ++f)
    for (size_t k = 0; k < 4; k += 2) {
      const float x = tr[size_t(f)][k], y = tr[size_t(f)][k + 1];
      float dx, dy;
      sample_displacement(ref.plane(f, 0), ref.plane(f, 1), H, W, x, y, dx, dy);
      CHECK(std::fabs(x + dx - xy[k]) < 1e-2f);
      CHECK(std::fabs(y + dy - xy[k + 1]) < 1e-2f);
      CHECK(std::hypot(x - xy[k], y - xy[k + 1]) > 1.0);  // they did move
    }
}

TEST_CASE("endpoint_error counts only masked pixels; shape mismatches are refused") {
  Video a(Shape{2, 2, 3, 4}), b(Shape{2, 2, 3, 4});
  std::vector<bool> mask(24, false);
  a.at(1, 0, 1, 1) = 3, a.at(1, 1, 1, 1) = 4;  // error 5 at one pixel
  a.at(1, 0, 2, 2) = 100;                      // outside the mask
  mask[12 + 5] = true, mask[12 + 0] = true;
  const EndpointError e = endpoint_error(a, b, mask);
  CHECK(e.pixels == 2);
  CHECK(e.mean_px == doctest::Approx(2.5));
  CHECK_THROWS(endpoint_error(a, Video(Shape{2, 2, 3, 5}), mask));
  CHECK_THROWS(reference_field(Video(Shape{2, 1, 3, 4}), 0));
}

TEST_CASE("the simulator's true motion warps frame 0 onto every later frame on the object") {
  // truth_f(p) = truth_0(p + D_f(p)) where the object is: the warped first frame must match the
  // frame far better than the first frame itself (no motion) does.
  for (const std::string name : {"hydra", "duck", "hand"}) {
    CAPTURE(name);
    const int F = 6, H = 72, W = 96;
    const Video v = render_scene(name, F, 1, H, W, 3);
    const Video m = scene_motion(name, F, H, W, 3);
    REQUIRE(m.shape == Shape{F, 2, H, W});
    double warped = 0, still = 0;
    long n = 0;
    for (int f = 1; f < F; ++f)
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          if (v.at(f, 0, y, x) < 0.3f) continue;
          // Bilinear sample of frame 0 at p + D.
          const float sx = std::clamp(x + m.at(f, 0, y, x), 0.f, float(W - 1)), sy = std::clamp(y + m.at(f, 1, y, x), 0.f, float(H - 1));
          const int x0 = std::min(int(sx), W - 2), y0 = std::min(int(sy), H - 2);
          const float ax = sx - x0, ay = sy - y0;
          const float s = (v.at(0, 0, y0, x0) * (1 - ax) + v.at(0, 0, y0, x0 + 1) * ax) * (1 - ay) +
                          (v.at(0, 0, y0 + 1, x0) * (1 - ax) + v.at(0, 0, y0 + 1, x0 + 1) * ax) * ay;
          warped += std::fabs(s - v.at(f, 0, y, x));
          still += std::fabs(v.at(0, 0, y, x) - v.at(f, 0, y, x));
          ++n;
        }
    REQUIRE(n > 100);
    MESSAGE(name << ": mean |error| on the object warped " << warped / n << ", not warped " << still / n);
    CHECK(warped < 0.4 * still);
  }
  const Video s = scene_motion("static", 3, 20, 20, 1);
  for (float x : s.data) CHECK(x == 0.f);
  CHECK_THROWS(scene_motion("nope", 3, 20, 20, 1));
}
