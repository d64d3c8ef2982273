#include "sim/procedural.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct P {
  double x, y;
};
P operator+(P a, P b) { return {a.x + b.x, a.y + b.y}; }
P operator-(P a, P b) { return {a.x - b.x, a.y - b.y}; }
P operator*(double s, P a) { return {s * a.x, s * a.y}; }
double dot(P a, P b) { return a.x * b.x + a.y * b.y; }
double len(P a) { return std::sqrt(dot(a, a)); }
P rot(P a, double t) { return {std::cos(t) * a.x - std::sin(t) * a.y, std::sin(t) * a.x + std::cos(t) * a.y}; }

double uni(Rng& r, double lo, double hi) { return lo + (hi - lo) * double(r.uniform()); }
int pick(Rng& r, int n) { return int(r.next() % uint64_t(n)); }

// A sum of five plane waves of random direction, periods log-uniform in [lo, hi] pixels:
// values in [floor, 1].
struct Texture {
  double kx[5] = {}, ky[5] = {}, ph[5] = {}, floor = 0.5;
  double at(P u) const {
    double s = 0;
    for (int k = 0; k < 5; ++k) s += std::sin(kx[k] * u.x + ky[k] * u.y + ph[k]);
    const double v = std::clamp(0.5 + 0.32 * s, 0.0, 1.0);  // s has a standard deviation of about 1.6
    return floor + (1 - floor) * v;
  }
};
Texture texture(Rng& r, double floor, double lo = 4, double hi = 16) {
  Texture t;
  t.floor = floor;
  for (int k = 0; k < 5; ++k) {
    const double period = std::exp(uni(r, std::log(lo), std::log(hi))), a = uni(r, 0, 2 * kPi);
    t.kx[k] = 2 * kPi / period * std::cos(a), t.ky[k] = 2 * kPi / period * std::sin(a), t.ph[k] = uni(r, 0, 2 * kPi);
  }
  return t;
}

// What an object looks like: brightness x texture x colour (largest component 1; mono: 1).
struct Look {
  double rgb[3] = {1, 1, 1}, bright = 1;
  Texture tex;
  double value(int channel, int channels, P u) const { return bright * tex.at(u) * (channels == 1 ? 1.0 : rgb[channel]); }
};
Look look(Rng& r, double bright, double tex_floor, double saturation, double period_lo = 4, double period_hi = 16) {
  Look l;
  l.bright = bright;
  l.tex = texture(r, tex_floor, period_lo, period_hi);
  const double h = uni(r, 0, 6), s = saturation;  // HSV with value 1
  const double c = s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = 1 - c;
  const int sector = int(h);
  const double rgb[6][3] = {{c, x, 0}, {x, c, 0}, {0, c, x}, {0, x, c}, {x, 0, c}, {c, 0, x}};
  for (int k = 0; k < 3; ++k) l.rgb[k] = rgb[std::min(sector, 5)][k] + m;
  return l;
}

// Shapes in object coordinates (pixels, centred at 0): signed distances.
enum class Form { Disk, Ellipse, Box, Blob };
struct Outline {
  Form form = Form::Disk;
  double a = 10, b = 10, corner = 2;  // radius, or half sizes
  double lobe_amp[3] = {}, lobe_ph[3] = {};  // Blob: r(theta) = a (1 + sum amp_k cos((k + 2) theta + ph_k))
  double sdf(P u) const {
    switch (form) {
      case Form::Disk: return len(u) - a;
      case Form::Ellipse: {
        const double k = std::sqrt(u.x * u.x / (a * a) + u.y * u.y / (b * b));
        return (k - 1) * std::min(a, b);
      }
      case Form::Box: {
        const double qx = std::fabs(u.x) - a + corner, qy = std::fabs(u.y) - b + corner;
        return len({std::max(qx, 0.0), std::max(qy, 0.0)}) + std::min(std::max(qx, qy), 0.0) - corner;
      }
      case Form::Blob: {
        const double t = std::atan2(u.y, u.x);
        double r = 1;
        for (int k = 0; k < 3; ++k) r += lobe_amp[k] * std::cos((k + 2) * t + lobe_ph[k]);
        return (len(u) - a * r) * 0.85;  // an approximate distance: a lobed radius is not one
      }
    }
    return 1e9;
  }
  double extent() const { return form == Form::Disk || form == Form::Blob ? a * 1.3 : std::max(a, b); }
};
Outline outline(Rng& r, double size, bool elongated) {
  Outline o;
  const int f = elongated ? 1 + pick(r, 2) : pick(r, 4);
  o.form = Form(f);
  const double aspect = elongated ? uni(r, 0.22, 0.4) : uni(r, 0.6, 1.0);
  o.a = size, o.b = size * aspect;
  if (o.form == Form::Disk) o.b = o.a;
  o.corner = std::min(o.a, o.b) * uni(r, 0.1, 0.5);
  for (int k = 0; k < 3; ++k) o.lobe_amp[k] = uni(r, 0, 0.12), o.lobe_ph[k] = uni(r, 0, 2 * kPi);
  return o;
}

// A drawn object and how it moves: rigid (centre path and turn) or deforming (radial scale that
// grows and wobbles with the angle), from time 0 (first frame) to 1 (last).
struct Body {
  Outline shape;
  Look look;
  bool moves = false, deforms = false;
  P c0{0, 0}, c1{0, 0}, bend{0, 0};
  double turn0 = 0, turn1 = 0;
  double g0 = 1, g1 = 1, wob = 0, wob_k = 3, wob_w = 0, wob_ph = 0;
  P centre(double t) const { return c0 + t * (c1 - c0) + std::sin(kPi * t) * bend; }
  double turn(double t) const { return turn0 + t * (turn1 - turn0); }
  double scale(double theta, double t) const {
    return (g0 + t * (g1 - g0)) * (1 + wob * std::sin(wob_k * theta + wob_w * t + wob_ph));
  }
  // Image point p at time t -> object coordinates u; `s` the local scale (pixels per object unit).
  P to_object(P p, double t, double& s) const {
    const P d = rot(p - centre(t), -turn(t));
    s = deforms ? scale(std::atan2(d.y, d.x), t) : 1.0;
    return (1 / s) * d;
  }
  P from_object(P u, double t) const {
    const double s = deforms ? scale(std::atan2(u.y, u.x), t) : 1.0;
    return centre(t) + rot(s * u, turn(t));
  }
};

// A flagellum: a polyline of kSegs segments from `base` on a body, beating with a wave that
// travels along it and grows towards the tip.
constexpr int kSegs = 20;
struct Flagellum {
  P base{0, 0};
  double a0 = 0, length = 20, amp = 0.6, cycles = 1, k = 4, ph = 0, half_width = 0.8, bright = 1;
  std::vector<P> points(double t) const {
    std::vector<P> q{base};
    P at = base;
    for (int i = 1; i <= kSegs; ++i) {
      const double s = double(i) / kSegs, a = a0 + amp * s * std::sin(2 * kPi * cycles * t - k * s + ph);
      at = at + (length / kSegs) * P{std::cos(a), std::sin(a)};
      q.push_back(at);
    }
    return q;
  }
  double width(int seg) const { return half_width * (1 - 0.4 * double(seg) / kSegs); }
};

struct Scene {
  bool background = false;
  Look bg;
  std::vector<Body> bodies;          // drawn in order, later on top
  std::vector<Flagellum> flagella;   // drawn before the bodies (their bases tuck under the body)
  std::string description;
};

double coverage(double d) { return std::clamp(0.5 - d, 0.0, 1.0); }

// A path of length `travel` through the field in a random direction, kept inside it by `margin`.
void path(Rng& r, Body& b, const SceneCase& c, double travel, double margin) {
  const double dir = uni(r, 0, 2 * kPi);
  P d{std::cos(dir), std::sin(dir)};
  const double W = c.width, H = c.height;
  // The longest travel along d that fits, then centre the path where it fits.
  const double fit_x = std::fabs(d.x) > 1e-9 ? (W - 2 * margin) / std::fabs(d.x) : 1e9;
  const double fit_y = std::fabs(d.y) > 1e-9 ? (H - 2 * margin) / std::fabs(d.y) : 1e9;
  travel = std::max(0.0, std::min(travel, 0.95 * std::min(fit_x, fit_y)));
  const P half = (travel / 2) * d;
  const double sx = std::max(0.0, (W - 2 * margin - std::fabs(2 * half.x)) / 2);
  const double sy = std::max(0.0, (H - 2 * margin - std::fabs(2 * half.y)) / 2);
  const P mid{W / 2 + uni(r, -sx, sx), H / 2 + uni(r, -sy, sy)};
  b.c0 = mid - half, b.c1 = mid + half;
  b.bend = (travel * uni(r, -0.15, 0.15)) * P{-d.y, d.x};
  b.moves = travel > 0;
}

// printf into a string (a scene's description).
template <class... Args>
std::string text_of(const char* fmt, Args... args) {
  char b[256];
  std::snprintf(b, sizeof b, fmt, args...);
  return b;
}

// A textured body of radius S x [lo, hi), a bar three times in ten, its look of brightness 0.5-1:
// the shapes of the scenes with several objects.
Body textured_body(Rng& r, double S, double lo, double hi, double sat) {
  Body b;
  b.shape = outline(r, S * uni(r, lo, hi), r.uniform() < 0.3f);
  b.look = look(r, uni(r, 0.5, 1.0), uni(r, 0.35, 0.65), sat);
  return b;
}

// One bright textured object drifting across the field. Returns its description.
std::string translate_scene(Rng& r, const SceneCase& c, double S, double sat, Scene& sc) {
  Body b;
  b.shape = outline(r, S * uni(r, 0.12, 0.22), false);
  b.look = look(r, uni(r, 0.85, 1.0), uni(r, 0.35, 0.6), sat);
  path(r, b, c, uni(r, 0.35, 0.7) * c.width, b.shape.extent() + 1);
  b.turn0 = uni(r, -kPi, kPi), b.turn1 = b.turn0 + uni(r, -0.3, 0.3);
  sc.bodies.push_back(b);
  return text_of("a bright textured object (%.0f px across) drifting %.0f px", 2 * b.shape.a,
                len(b.c1 - b.c0));
}

// A textured bar turning about a slowly moving centre. Returns its description.
std::string rotate_scene(Rng& r, const SceneCase& c, double S, double sat, Scene& sc) {
  Body b;
  b.shape = outline(r, S * uni(r, 0.25, 0.4), true);
  b.look = look(r, uni(r, 0.8, 1.0), uni(r, 0.35, 0.6), sat);
  const double turn = uni(r, 40, 100) * kPi / 180 * (r.uniform() < 0.5f ? -1 : 1);
  b.turn0 = uni(r, -kPi, kPi), b.turn1 = b.turn0 + turn;
  path(r, b, c, uni(r, 0, 0.1) * S, b.shape.extent() + 1);
  b.moves = true;
  sc.bodies.push_back(b);
  return text_of("a textured bar (%.0f px long) turning %.0f degrees", 2 * b.shape.a, turn * 180 / kPi);
}

// A textured blob growing or shrinking, its outline wobbling. Returns its description.
std::string deform_scene(Rng& r, const SceneCase& c, double S, double sat, Scene& sc) {
  Body b;
  b.shape = outline(r, S * uni(r, 0.2, 0.3), false);
  if (b.shape.form == Form::Box || b.shape.form == Form::Ellipse) b.shape.form = Form::Blob;
  b.look = look(r, uni(r, 0.8, 1.0), uni(r, 0.35, 0.6), sat);
  const double g = uni(r, 0.6, 0.8);
  const bool grows = r.uniform() < 0.7f;
  b.g0 = grows ? g : 1.0, b.g1 = grows ? 1.0 : g;
  b.wob = uni(r, 0.04, 0.12), b.wob_k = 2 + pick(r, 3), b.wob_w = 2 * kPi * uni(r, 0.5, 1.5), b.wob_ph = uni(r, 0, 2 * kPi);
  b.deforms = b.moves = true;
  path(r, b, c, uni(r, 0, 0.12) * S, b.shape.extent() * 1.15 + 1);
  b.turn0 = b.turn1 = uni(r, -kPi, kPi);
  sc.bodies.push_back(b);
  return text_of("a textured blob %s from %.0f%% to %.0f%% of its size, wobbling", grows ? "growing" : "shrinking",
                100 * b.g0 / std::max(b.g0, b.g1), 100 * b.g1 / std::max(b.g0, b.g1));
}

// A still body with one to three beating flagella (thin motion). Returns its description.
std::string thin_scene(Rng& r, const SceneCase& c, double S, double sat, Scene& sc) {
  const P mid{c.width / 2.0, c.height / 2.0};
  Body b;
  b.shape.form = Form::Ellipse;
  b.shape.a = S * uni(r, 0.12, 0.18), b.shape.b = b.shape.a * uni(r, 0.55, 0.85);
  b.look = look(r, uni(r, 0.6, 0.85), uni(r, 0.4, 0.65), sat);
  b.c0 = b.c1 = mid + P{uni(r, -0.1, 0.1) * S, uni(r, -0.1, 0.1) * S};
  b.turn0 = b.turn1 = uni(r, -kPi, kPi);
  const int n = 1 + pick(r, 3);
  const double cycles = uni(r, 0.8, 2.0);
  for (int i = 0; i < n; ++i) {
    Flagellum fl;
    const double at = uni(r, 0, 2 * kPi) + 2 * kPi * i / n;  // spread round the body
    const P on{b.shape.a * 0.9 * std::cos(at), b.shape.b * 0.9 * std::sin(at)};
    fl.base = b.c0 + rot(on, b.turn0);
    fl.a0 = std::atan2(on.y / (b.shape.b * b.shape.b), on.x / (b.shape.a * b.shape.a)) + b.turn0;  // the outward normal
    fl.length = S * uni(r, 0.25, 0.4), fl.amp = uni(r, 0.4, 0.9), fl.cycles = cycles * uni(r, 0.8, 1.25);
    fl.k = uni(r, 3, 6), fl.ph = uni(r, 0, 2 * kPi), fl.half_width = uni(r, 0.55, 0.9), fl.bright = uni(r, 0.7, 1.0);
    sc.flagella.push_back(fl);
  }
  sc.bodies.push_back(b);
  return text_of("a still textured body (%.0f px) with %d flagella (%.0f px long, ~%.1f px wide) beating %.1f times",
                2 * b.shape.a, n, sc.flagella[0].length, 2 * sc.flagella[0].half_width, cycles);
}

// Two to four objects on independent paths. Returns its description.
std::string movers_scene(Rng& r, const SceneCase& c, double S, double sat, Scene& sc) {
  const int n = 2 + pick(r, 3);
  for (int i = 0; i < n; ++i) {
    Body b = textured_body(r, S, 0.07, 0.13, sat);
    path(r, b, c, uni(r, 0.2, 0.6) * S, b.shape.extent() + 1);
    b.turn0 = uni(r, -kPi, kPi), b.turn1 = b.turn0 + uni(r, -0.6, 0.6);
    sc.bodies.push_back(b);
  }
  return text_of("%d textured objects on independent paths", n);
}

// Three to five objects that do not move. Returns its description.
std::string still_scene(Rng& r, const SceneCase& c, double S, double sat, Scene& sc) {
  const int n = 3 + pick(r, 3);
  for (int i = 0; i < n; ++i) {
    Body b = textured_body(r, S, 0.08, 0.2, sat);
    const double m = b.shape.extent();
    b.c0 = b.c1 = P{uni(r, m, std::max(m, c.width - m)), uni(r, m, std::max(m, c.height - m))};
    b.turn0 = b.turn1 = uni(r, -kPi, kPi);
    sc.bodies.push_back(b);
  }
  return text_of("%d textured objects, still", n);
}

Scene make_scene(const SceneCase& c, Rng& r) {
  Scene sc;
  const double S = std::min(c.height, c.width);
  const bool colour = c.channels == 3;
  const double drawn = uni(r, 0.35, 0.8);  // drawn for mono too: the same shapes and paths either way
  const double sat = colour ? drawn : 0;
  const bool still = c.klass == "still";
  sc.background = r.uniform() < (still ? 0.5f : 1.f / 3.f);
  // A dim, smooth background (periods of 12-40 px): a dish, a slide, a wall behind the object.
  if (sc.background) sc.bg = look(r, uni(r, 0.12, 0.3), 0.5, sat * 0.5, 12, 40);
  const std::string text = c.klass == "translate" ? translate_scene(r, c, S, sat, sc)
                           : c.klass == "rotate"    ? rotate_scene(r, c, S, sat, sc)
                           : c.klass == "deform"    ? deform_scene(r, c, S, sat, sc)
                           : c.klass == "thin"      ? thin_scene(r, c, S, sat, sc)
                           : c.klass == "movers"    ? movers_scene(r, c, S, sat, sc)
                                                    : still_scene(r, c, S, sat, sc);
  sc.description = c.klass + ": " + text + (sc.background ? ", on a dim still background" : "");
  return sc;
}

// The segment of a flagellum nearest to p (signed distance to its tube), with where p sits
// relative to it: the parameter along it and the offset, for the motion to frame 0.
struct Near {
  double d = 1e9, u = 0;
  int seg = -1;
  P offset{0, 0};
};
Near nearest(const std::vector<P>& q, const Flagellum& fl, P p) {
  Near n;
  for (int k = 0; k + 1 < int(q.size()); ++k) {
    const P a = q[size_t(k)], ab = q[size_t(k) + 1] - a, ap = p - a;
    const double u = std::clamp(dot(ap, ab) / std::max(1e-12, dot(ab, ab)), 0.0, 1.0);
    const P off = ap - u * ab;
    const double d = len(off) - fl.width(k);
    if (d < n.d) n = {d, u, k, off};
  }
  return n;
}

}  // namespace

const std::vector<std::string>& scene_classes() {
  static const std::vector<std::string> c = {"translate", "rotate", "deform", "thin", "movers", "still"};
  return c;
}

ProceduralScene procedural_scene(const SceneCase& c) {
  const auto& cls = scene_classes();
  if (std::find(cls.begin(), cls.end(), c.klass) == cls.end()) {
    std::string list;
    for (const auto& n : cls) list += (list.empty() ? "" : ", ") + n;
    bad_input("scene class '" + c.klass + "' does not exist; the classes: " + list);
  }
  if (c.frames < 1 || c.frames > 10000) bad_input("scene frames " + std::to_string(c.frames) + ": must be 1..10000");
  if (c.channels != 1 && c.channels != 3) bad_input("scene channels " + std::to_string(c.channels) + ": must be 1 or 3");
  if (c.height < 16 || c.width < 16 || c.height > 4096 || c.width > 4096)
    bad_input("scene size " + std::to_string(c.height) + "x" + std::to_string(c.width) + ": each side must be 16..4096");
  Rng r(c.seed * 0x9E3779B97F4A7C15ull + 0x51ED);
  const Scene sc = make_scene(c, r);
  ProceduralScene out;
  out.description = sc.description;
  out.frames = Video(Shape{c.frames, c.channels, c.height, c.width});
  out.motion = Video(Shape{c.frames, 2, c.height, c.width});
  std::vector<std::vector<P>> flag0;
  for (const Flagellum& fl : sc.flagella) flag0.push_back(fl.points(0));
  std::vector<double> v(size_t(c.channels));
  for (int f = 0; f < c.frames; ++f) {
    const double t = c.frames > 1 ? double(f) / (c.frames - 1) : 0.0;
    std::vector<std::vector<P>> flag;
    for (const Flagellum& fl : sc.flagella) flag.push_back(fl.points(t));
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) {
        const P p{x + 0.5, y + 0.5};
        std::fill(v.begin(), v.end(), 0.0);
        P motion{0, 0};  // of the layer drawn on top (covering at least half the pixel)
        if (sc.background)
          for (int ch = 0; ch < c.channels; ++ch) v[size_t(ch)] = sc.bg.value(ch, c.channels, p);
        auto paint = [&](double cover, auto&& value, P m) {
          if (cover <= 0) return;
          for (int ch = 0; ch < c.channels; ++ch) v[size_t(ch)] = v[size_t(ch)] * (1 - cover) + value(ch) * cover;
          if (cover >= 0.5) motion = m;
        };
        for (size_t i = 0; i < sc.flagella.size(); ++i) {
          const Flagellum& fl = sc.flagella[i];
          const Near n = nearest(flag[i], fl, p);
          if (n.seg < 0) continue;
          const std::vector<P>& q = flag[i];
          const std::vector<P>& q0 = flag0[i];
          const P ab = q[size_t(n.seg) + 1] - q[size_t(n.seg)], ab0 = q0[size_t(n.seg) + 1] - q0[size_t(n.seg)];
          const double turn = std::atan2(ab0.y, ab0.x) - std::atan2(ab.y, ab.x);
          const P at0 = q0[size_t(n.seg)] + n.u * ab0 + rot(n.offset, turn);
          paint(coverage(n.d), [&](int ch) { return fl.bright * (c.channels == 1 ? 1.0 : sc.bodies[0].look.rgb[ch]); }, at0 - p);
        }
        for (const Body& b : sc.bodies) {
          double s = 1;
          const P u = b.to_object(p, t, s);
          const double d = b.shape.sdf(u) * s;
          paint(coverage(d), [&](int ch) { return b.look.value(ch, c.channels, u); },
                b.moves ? b.from_object(u, 0) - p : P{0, 0});
        }
        for (int ch = 0; ch < c.channels; ++ch) out.frames.at(f, ch, y, x) = float(std::clamp(v[size_t(ch)], 0.0, 1.0));
        out.motion.at(f, 0, y, x) = f == 0 ? 0.f : float(motion.x);
        out.motion.at(f, 1, y, x) = f == 0 ? 0.f : float(motion.y);
      }
  }
  return out;
}

}  // namespace stinr
