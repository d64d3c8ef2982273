#include "sim/scenes.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "sim/builtin.hpp"

namespace stinr {
namespace {

struct P {
  double x, y;
};
P operator-(P a, P b) { return {a.x - b.x, a.y - b.y}; }
double dot(P a, P b) { return a.x * b.x + a.y * b.y; }
double len(P a) { return std::sqrt(dot(a, a)); }

// Distance from p to the segment ab.
double seg(P p, P a, P b) {
  const P ab = b - a, ap = p - a;
  const double t = std::clamp(dot(ap, ab) / std::max(1e-12, dot(ab, ab)), 0.0, 1.0);
  return len({ap.x - t * ab.x, ap.y - t * ab.y});
}
// Signed distance to an axis-aligned rounded box centred at c, half sizes h, corner radius r.
double rbox(P p, P c, P h, double r) {
  const double qx = std::fabs(p.x - c.x) - h.x + r, qy = std::fabs(p.y - c.y) - h.y + r;
  return len({std::max(qx, 0.0), std::max(qy, 0.0)}) + std::min(std::max(qx, qy), 0.0) - r;
}
double ellipse(P p, P c, double rx, double ry) {  // approximate signed distance
  const double dx = (p.x - c.x) / rx, dy = (p.y - c.y) / ry, k = std::sqrt(dx * dx + dy * dy);
  return (k - 1) * std::min(rx, ry);
}

// A colour with its grey value, for mono rendering.
struct Paint {
  double r, g, b, grey;
};

struct Canvas {
  int h, w, channels;
  double px;  // one pixel in scene units
  Video* v;
  int frame;
  // Paints `paint * shade` where the signed distance d < 0, antialiased over one pixel.
  void put(int y, int x, double d, const Paint& paint, double shade = 1) {
    const double cover = std::clamp(0.5 - d / px, 0.0, 1.0);
    if (cover <= 0) return;
    const double c[3] = {paint.r, paint.g, paint.b};
    for (int ch = 0; ch < channels; ++ch) {
      float& dst = v->at(frame, ch, y, x);
      const double val = (channels == 1 ? paint.grey : c[ch]) * shade;
      dst = float(dst * (1 - cover) + std::clamp(val, 0.0, 1.0) * cover);
    }
  }
};

template <class F>
void for_pixels(const Canvas& cv, F&& f) {
  const double s = std::min(cv.h, cv.w);
  for (int y = 0; y < cv.h; ++y)
    for (int x = 0; x < cv.w; ++x) f(y, x, P{(x + 0.5 - cv.w / 2.0) / s, (y + 0.5 - cv.h / 2.0) / s});
}

void hydra(Canvas& cv, double t, uint64_t seed) {
  Rng rng(seed);
  const Paint body{0.45, 0.75, 0.55, 0.75}, arm{0.55, 0.9, 0.6, 0.9};
  const int n = 6, segs = 24;
  std::vector<std::vector<P>> arms(n);
  const P base{0.0, -0.06};
  for (int j = 0; j < n; ++j) {
    const double a0 = -M_PI / 2 + (j - (n - 1) / 2.0) * 0.42 + rng.uniform(-0.08f, 0.08f);
    const double phase = rng.uniform(0.f, 6.283f), L = 0.26 + 0.05 * rng.uniform();
    P q = base;
    arms[size_t(j)].push_back(q);
    for (int k = 1; k <= segs; ++k) {
      const double s = double(k) / segs;
      // A wave travelling outwards along the tentacle, stronger towards the tip.
      const double a = a0 + 0.75 * s * std::sin(2 * M_PI * 1.2 * t + 5.0 * s + phase);
      q = {q.x + L / segs * std::cos(a), q.y + L / segs * std::sin(a)};
      arms[size_t(j)].push_back(q);
    }
  }
  for_pixels(cv, [&](int y, int x, P p) {
    // Body: a capsule, brighter towards its top, with a faint ring texture.
    const double db = seg(p, {0.0, 0.28}, {0.0, -0.04}) - 0.055;
    cv.put(y, x, db, body, 0.8 + 0.2 * std::cos(60 * p.y));
    for (const auto& a : arms) {
      double d = 1e9;
      for (size_t k = 0; k + 1 < a.size(); ++k) {
        const double taper = 0.017 - 0.009 * double(k) / double(a.size());
        d = std::min(d, seg(p, a[k], a[k + 1]) - taper);
      }
      cv.put(y, x, d, arm);
    }
  });
}

void duck(Canvas& cv, double t) {
  const double sc = 0.55 + 0.45 * t;
  const Paint body{1.0, 0.85, 0.25, 0.8}, beak{1.0, 0.5, 0.1, 0.55}, eye{0.05, 0.05, 0.1, 0.05};
  for_pixels(cv, [&](int y, int x, P p) {
    const P q{p.x / sc, p.y / sc};  // object coordinates: the texture grows with the duck
    const double feathers = 0.75 + 0.25 * std::sin(45 * q.x + 12 * std::sin(20 * q.y));
    cv.put(y, x, ellipse(q, {-0.02, 0.08}, 0.24, 0.14) * sc, body, feathers);
    cv.put(y, x, (len(q - P{0.14, -0.11}) - 0.085) * sc, body, 0.95);
    cv.put(y, x, ellipse(q, {0.25, -0.095}, 0.06, 0.025) * sc, beak);
    cv.put(y, x, (len(q - P{0.165, -0.13}) - 0.016) * sc, eye);
  });
}

void hand(Canvas& cv, double t) {
  const double a = -0.35 + 0.7 * t, ca = std::cos(a), sa = std::sin(a);
  const P shift{-0.12 + 0.24 * t, 0.04 * std::sin(M_PI * t)};
  const Paint skin{0.95, 0.75, 0.6, 0.8};
  const double fx[4] = {-0.08, -0.027, 0.027, 0.08}, fl[4] = {0.15, 0.19, 0.18, 0.14};
  for_pixels(cv, [&](int y, int x, P p) {
    const P r = p - shift, q{ca * r.x + sa * r.y, -sa * r.x + ca * r.y};  // into the hand's frame
    double d = rbox(q, {0.0, 0.1}, {0.11, 0.12}, 0.03);
    for (int i = 0; i < 4; ++i) d = std::min(d, seg(q, {fx[i], 0.0}, {fx[i], -fl[i]}) - 0.022);
    d = std::min(d, seg(q, {0.1, 0.12}, {0.2, -0.01}) - 0.025);
    cv.put(y, x, d, skin, 0.65 + 0.35 * (0.5 - q.y));  // shading fixed to the hand shows its rotation
  });
}

}  // namespace

const std::vector<std::string>& scene_names() {
  static const std::vector<std::string> names = {"hydra", "duck", "hand", "static"};
  return names;
}

Video render_scene(const std::string& name, int frames, int channels, int height, int width, uint64_t seed) {
  const auto& names = scene_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    bad_input("--scene '" + name + "' does not exist; built-in scenes: " + list);
  }
  if (frames < 1 || frames > 10000) bad_input("--frames " + std::to_string(frames) + ": must be 1..10000");
  if (channels != 1 && channels != 3) bad_input("--channels " + std::to_string(channels) + ": must be 1 or 3");
  if (height < 16 || width < 16 || height > 4096 || width > 4096)
    bad_input("--size " + std::to_string(height) + " " + std::to_string(width) + ": each side must be 16..4096");
  Video v(Shape{frames, channels, height, width});
  if (name == "static") {
    const Video chart = test_chart(height, width, channels);
    for (int f = 0; f < frames; ++f) std::copy(chart.data.begin(), chart.data.end(), v.plane(f, 0));
    return v;
  }
  for (int f = 0; f < frames; ++f) {
    Canvas cv{height, width, channels, 1.0 / std::min(height, width), &v, f};
    const double t = frames > 1 ? double(f) / (frames - 1) : 0.0;
    if (name == "hydra") hydra(cv, t, seed);
    else if (name == "duck") duck(cv, t);
    else hand(cv, t);
  }
  return v;
}

}  // namespace stinr
