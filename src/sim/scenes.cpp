#include "sim/scenes.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "sim/builtin.hpp"
#include "sim/procedural.hpp"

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

// The hydra's tentacles at time t: each a polyline of 25 points from the body outwards.
constexpr int kArms = 6, kArmSegs = 24;
std::vector<std::vector<P>> hydra_arms(double t, uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<P>> arms(kArms);
  const P base{0.0, -0.06};
  for (int j = 0; j < kArms; ++j) {
    const double a0 = -M_PI / 2 + (j - (kArms - 1) / 2.0) * 0.42 + rng.uniform(-0.08f, 0.08f);
    const double phase = rng.uniform(0.f, 6.283f), L = 0.26 + 0.05 * rng.uniform();
    P q = base;
    arms[size_t(j)].push_back(q);
    for (int k = 1; k <= kArmSegs; ++k) {
      const double s = double(k) / kArmSegs;
      // A wave travelling outwards along the tentacle, stronger towards the tip.
      const double a = a0 + 0.75 * s * std::sin(2 * M_PI * 1.2 * t + 5.0 * s + phase);
      q = {q.x + L / kArmSegs * std::cos(a), q.y + L / kArmSegs * std::sin(a)};
      arms[size_t(j)].push_back(q);
    }
  }
  return arms;
}
double arm_taper(size_t k, size_t points) { return 0.017 - 0.009 * double(k) / double(points); }

void hydra(Canvas& cv, double t, uint64_t seed) {
  const Paint body{0.45, 0.75, 0.55, 0.75}, arm{0.55, 0.9, 0.6, 0.9};
  const std::vector<std::vector<P>> arms = hydra_arms(t, seed);
  for_pixels(cv, [&](int y, int x, P p) {
    // Body: a capsule, brighter towards its top, with a faint ring texture.
    const double db = seg(p, {0.0, 0.28}, {0.0, -0.04}) - 0.055;
    cv.put(y, x, db, body, 0.8 + 0.2 * std::cos(60 * p.y));
    for (const auto& a : arms) {
      double d = 1e9;
      for (size_t k = 0; k + 1 < a.size(); ++k) {
        d = std::min(d, seg(p, a[k], a[k + 1]) - arm_taper(k, a.size()));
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

// Where the scene point at p (time t) is at time 0, for the true motion fields.
P cross_rot(P r, double from, double to) {  // r rotated by (to - from)
  const double c = std::cos(to - from), s = std::sin(to - from);
  return {c * r.x - s * r.y, s * r.x + c * r.y};
}

P hydra_to_first(P p, const std::vector<std::vector<P>>& arms, const std::vector<std::vector<P>>& arms0, double px) {
  // The tentacle covering p (the nearest, within the one-pixel antialiasing), the segment and
  // the offset from it; the same segment at time 0 carries the offset, turned with it. The body
  // does not move.
  double best = 1e9;
  P out = p;
  for (size_t j = 0; j < arms.size(); ++j)
    for (size_t k = 0; k + 1 < arms[j].size(); ++k) {
      const P a = arms[j][k], b = arms[j][k + 1], ab = b - a, ap = p - a;
      const double u = std::clamp(dot(ap, ab) / std::max(1e-12, dot(ab, ab)), 0.0, 1.0);
      const P r{ap.x - u * ab.x, ap.y - u * ab.y};
      const double d = len(r) - arm_taper(k, arms[j].size());
      if (d >= best || d >= 0.5 * px) continue;
      best = d;
      const P a0 = arms0[j][k], ab0 = arms0[j][k + 1] - a0;
      const P r0 = cross_rot(r, std::atan2(ab.y, ab.x), std::atan2(ab0.y, ab0.x));
      out = {a0.x + u * ab0.x + r0.x, a0.y + u * ab0.y + r0.y};
    }
  return out;
}

}  // namespace

const std::vector<std::string>& scene_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"hydra", "duck", "hand", "static"};
    for (const std::string& c : scene_classes()) n.push_back(c);
    return n;
  }();
  return names;
}

namespace {
bool is_procedural(const std::string& name) {
  const auto& c = scene_classes();
  return std::find(c.begin(), c.end(), name) != c.end();
}
void check_scene(const std::string& name, int frames, int channels, int height, int width) {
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
}
}  // namespace

Video render_scene(const std::string& name, int frames, int channels, int height, int width, uint64_t seed) {
  check_scene(name, frames, channels, height, width);
  if (is_procedural(name)) return procedural_scene({name, frames, channels, height, width, seed}).frames;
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

Video scene_motion(const std::string& name, int frames, int height, int width, uint64_t seed) {
  check_scene(name, frames, 1, height, width);
  if (is_procedural(name)) return procedural_scene({name, frames, 1, height, width, seed}).motion;
  Video v(Shape{frames, 2, height, width});
  if (name == "static") return v;
  const double sz = std::min(height, width), px = 1.0 / sz;
  const auto arms0 = name == "hydra" ? hydra_arms(0.0, seed) : std::vector<std::vector<P>>{};
  for (int f = 1; f < frames; ++f) {
    const double t = double(f) / (frames - 1);
    const auto arms = name == "hydra" ? hydra_arms(t, seed) : std::vector<std::vector<P>>{};
    // The duck: scaled about the origin; the hand: rotated about its centre and shifted.
    const double sc = 0.55 + 0.45 * t, sc0 = 0.55;
    const double a = -0.35 + 0.7 * t, a0 = -0.35;
    const P shift{-0.12 + 0.24 * t, 0.04 * std::sin(M_PI * t)}, shift0{-0.12, 0.0};
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const P p{(x + 0.5 - width / 2.0) / sz, (y + 0.5 - height / 2.0) / sz};
        P p0 = p;
        if (name == "hydra") p0 = hydra_to_first(p, arms, arms0, px);
        else if (name == "duck") p0 = {p.x * sc0 / sc, p.y * sc0 / sc};
        else {
          const P r = cross_rot(p - shift, a, a0);
          p0 = {r.x + shift0.x, r.y + shift0.y};
        }
        v.at(f, 0, y, x) = float((p0.x - p.x) * sz);
        v.at(f, 1, y, x) = float((p0.y - p.y) * sz);
      }
  }
  return v;
}

}  // namespace stinr
