// The procedural scene classes of the quality benchmark (sim/procedural.hpp): their true motion
// warps frame 0 onto every later frame where something moves, the still parts do not move, the
// same case gives the same bits, and mono and colour share shapes and paths.
#include <cmath>

#include "core/error.hpp"
#include "helpers.hpp"
#include "sim/procedural.hpp"
#include "sim/scenes.hpp"

using namespace stinr;

namespace {
float bilinear(const Video& v, int f, int c, float x, float y) {
  const int H = v.shape.height, W = v.shape.width;
  x = std::clamp(x, 0.f, float(W - 1)), y = std::clamp(y, 0.f, float(H - 1));
  const int x0 = std::min(int(x), W - 2), y0 = std::min(int(y), H - 2);
  const float ax = x - x0, ay = y - y0;
  return (v.at(f, c, y0, x0) * (1 - ax) + v.at(f, c, y0, x0 + 1) * ax) * (1 - ay) +
         (v.at(f, c, y0 + 1, x0) * (1 - ax) + v.at(f, c, y0 + 1, x0 + 1) * ax) * ay;
}
}  // namespace

TEST_CASE("procedural scenes: the true motion warps frame 0 onto later frames where things move") {
  for (const std::string klass : {"translate", "rotate", "deform", "thin", "movers"})
    for (uint64_t seed : {1u, 2u, 3u}) {
      CAPTURE(klass);
      CAPTURE(seed);
      const int F = 8, H = 60, W = 84;
      const ProceduralScene s = procedural_scene({klass, F, 1, H, W, seed});
      REQUIRE(s.frames.shape == Shape{F, 1, H, W});
      REQUIRE(s.motion.shape == Shape{F, 2, H, W});
      double warped = 0, still = 0, moved = 0;
      long n = 0;
      for (int f = 1; f < F; ++f)
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x) {
            const float dx = s.motion.at(f, 0, y, x), dy = s.motion.at(f, 1, y, x);
            if (s.frames.at(f, 0, y, x) < 0.3f || std::hypot(dx, dy) < 0.5f) continue;
            // Pixel centres: the field is in pixels between centres, as bilinear() indexes them.
            warped += std::fabs(bilinear(s.frames, 0, 0, x + dx, y + dy) - s.frames.at(f, 0, y, x));
            still += std::fabs(s.frames.at(0, 0, y, x) - s.frames.at(f, 0, y, x));
            moved += std::hypot(dx, dy);
            ++n;
          }
      REQUIRE(n > 20);
      MESSAGE(klass << " seed " << seed << ": " << n << " moving object pixels, mean motion " << moved / n
                    << " px, |error| warped " << warped / n << ", not warped " << still / n);
      CHECK(warped < 0.5 * still);
      CHECK(s.description.rfind(klass + ":", 0) == 0);
    }
}

TEST_CASE("procedural scenes: still parts have no motion, and cases replay bit for bit") {
  const ProceduralScene still = procedural_scene({"still", 5, 3, 48, 64, 7});
  for (float v : still.motion.data) CHECK(v == 0.f);
  for (int f = 1; f < 5; ++f)  // a still scene does not change
    for (size_t i = 0; i < still.frames.shape.plane() * 3; ++i) REQUIRE(still.frames.plane(f, 0)[i] == still.frames.plane(0, 0)[i]);
  // The flagellated cell's body stays put: the bright pixels whose motion is 0 (the body, and
  // edges a flagellum half covers) are, but for those edges, what the first frame shows there.
  const ProceduralScene thin = procedural_scene({"thin", 6, 1, 64, 80, 4});
  long zero = 0, same = 0;
  for (int f = 1; f < 6; ++f)
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 80; ++x)
        if (thin.motion.at(f, 0, y, x) == 0.f && thin.motion.at(f, 1, y, x) == 0.f && thin.frames.at(f, 0, y, x) > 0.3f) {
          ++zero;
          same += std::fabs(thin.frames.at(f, 0, y, x) - thin.frames.at(0, 0, y, x)) < 0.01f;
        }
  CHECK(zero > 300);
  MESSAGE("thin: " << same << " of " << zero << " still bright pixels unchanged");
  CHECK(same > 0.9 * double(zero));
  // Same case, same bits; mono and colour draw the same shapes and paths (the same motion).
  for (const std::string& klass : scene_classes()) {
    CAPTURE(klass);
    const ProceduralScene a = procedural_scene({klass, 4, 3, 40, 56, 11}), b = procedural_scene({klass, 4, 3, 40, 56, 11});
    CHECK(a.frames.data == b.frames.data);
    CHECK(a.motion.data == procedural_scene({klass, 4, 1, 40, 56, 11}).motion.data);
    CHECK(a.frames.data != procedural_scene({klass, 4, 3, 40, 56, 12}).frames.data);
    float peak = 0;
    for (float v : a.frames.data) {
      REQUIRE((v >= 0.f && v <= 1.f));
      peak = std::max(peak, v);
    }
    CHECK(peak > 0.3f);
  }
  // Through the built-in scene interface (stinr simulate --scene translate ...).
  CHECK(render_scene("rotate", 3, 1, 32, 48, 5).data == procedural_scene({"rotate", 3, 1, 32, 48, 5}).frames.data);
  CHECK(scene_motion("movers", 3, 32, 48, 5).data == procedural_scene({"movers", 3, 1, 32, 48, 5}).motion.data);
  CHECK_THROWS_AS(procedural_scene({"nope", 3, 1, 32, 48, 5}), Error);
  CHECK_THROWS_AS(procedural_scene({"thin", 0, 1, 32, 48, 5}), Error);
  CHECK_THROWS_AS(procedural_scene({"thin", 3, 2, 32, 48, 5}), Error);
  CHECK_THROWS_AS(procedural_scene({"thin", 3, 1, 8, 48, 5}), Error);
}
