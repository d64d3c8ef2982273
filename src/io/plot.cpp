#include "io/plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "core/error.hpp"

namespace stinr {
namespace {

using Surface = std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)>;
using Context = std::unique_ptr<cairo_t, void (*)(cairo_t*)>;

// A white picture to draw on, and its pixels as a Video when done.
struct Picture {
  Surface surface;
  Context cr;
  Picture(int w, int h)
      : surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h), &cairo_surface_destroy), cr(cairo_create(surface.get()), &cairo_destroy) {
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) throw Error(ErrorKind::OutOfResources, "plot: cannot make a picture");
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
    cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
  Video video() {
    cairo_surface_flush(surface.get());
    const int w = cairo_image_surface_get_width(surface.get()), h = cairo_image_surface_get_height(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    Video v(Shape{1, 3, h, w});
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        uint32_t p;
        std::memcpy(&p, data + size_t(y) * stride + size_t(x) * 4, 4);  // xRGB, native order
        v.at(0, 0, y, x) = float((p >> 16) & 255) / 255.f;
        v.at(0, 1, y, x) = float((p >> 8) & 255) / 255.f;
        v.at(0, 2, y, x) = float(p & 255) / 255.f;
      }
    return v;
  }
};

void colour(cairo_t* cr, const std::array<float, 3>& c) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Text anchored at (x, y): ax 0 left, 0.5 centre, 1 right; y the baseline.
void text(cairo_t* cr, double x, double y, const std::string& s, double ax = 0) {
  cairo_move_to(cr, x - ax * text_width(cr, s), y);
  cairo_show_text(cr, s.c_str());
}

// Linear ticks at 1, 2 or 5 x 10^k covering [lo, hi], about `want`; their labels with the
// decimals the step needs, so no two read the same.
struct Ticks {
  std::vector<double> at;
  std::vector<std::string> labels;
};

Ticks linear_ticks(double lo, double hi, int want) {
  const double raw = (hi - lo) / std::max(1, want);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  Ticks t;
  const int decimals = std::max(0, -int(std::floor(std::log10(step) + 1e-9)));
  const bool sci = std::max(std::fabs(lo), std::fabs(hi)) >= 1e5 || (std::max(std::fabs(lo), std::fabs(hi)) < 1e-3);
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    const double x = std::fabs(v) < 1e-12 * step ? 0 : v;
    char b[32];
    if (sci) std::snprintf(b, sizeof b, "%.*e", std::max(0, int(std::floor(std::log10(std::fabs(x) > 0 ? std::fabs(x) : 1))) - int(std::floor(std::log10(step)))), x);
    else std::snprintf(b, sizeof b, "%.*f", decimals, x);
    t.at.push_back(x), t.labels.push_back(b);
  }
  return t;
}

// Decades 10^k over [lo, hi] (in log10): labelled 1e-3, 0.01, ... 100, 1e3.
Ticks decade_ticks(double lo, double hi) {
  Ticks t;
  for (double d = std::ceil(lo - 1e-9); d <= hi + 1e-9; d += 1) {
    char b[32];
    const double v = std::pow(10.0, d);
    if (d >= -2 && d <= 3) std::snprintf(b, sizeof b, "%g", v);
    else std::snprintf(b, sizeof b, "1e%d", int(d));
    t.at.push_back(d), t.labels.push_back(b);
  }
  return t;
}

// The data's range on each axis (log10 of a log axis), padded; the plotting area in pixels.
struct Axes {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  double left = 0, top = 0, width = 0, height = 0;
  bool log_x = false, log_y = false;
  double X(double x) const { return left + ((log_x ? std::log10(x) : x) - xlo) / (xhi - xlo) * width; }
  double Y(double y) const { return top + height - ((log_y ? std::log10(y) : y) - ylo) / (yhi - ylo) * height; }
};

bool drawable(const PlotSpec& s, double x, double y) {
  return std::isfinite(x) && std::isfinite(y) && (!s.log_x || x > 0) && (!s.log_y || y > 0);
}

Axes data_range(const std::vector<PlotSeries>& series, const PlotSpec& spec) {
  Axes a;
  a.log_x = spec.log_x, a.log_y = spec.log_y;
  for (const auto& s : series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (drawable(spec, s.x[i], s.y[i])) {
        const double x = spec.log_x ? std::log10(s.x[i]) : s.x[i], y = spec.log_y ? std::log10(s.y[i]) : s.y[i];
        a.xlo = std::min(a.xlo, x), a.xhi = std::max(a.xhi, x), a.ylo = std::min(a.ylo, y), a.yhi = std::max(a.yhi, y);
      }
  if (!(a.xlo <= a.xhi)) bad_input("plot: no series has a point to draw");
  for (const PlotMark& m : spec.marks)
    if (std::isfinite(m.x) && (!spec.log_x || m.x > 0)) {
      const double x = spec.log_x ? std::log10(m.x) : m.x;
      a.xlo = std::min(a.xlo, x), a.xhi = std::max(a.xhi, x);
    }
  if (!spec.log_x)
    for (const PlotSpan& sp : spec.spans)
      if (std::isfinite(sp.x0) && std::isfinite(sp.x1)) a.xlo = std::min({a.xlo, sp.x0, sp.x1}), a.xhi = std::max({a.xhi, sp.x0, sp.x1});
  auto pad = [](double& lo, double& hi, bool log) {
    if (log) lo = std::floor(lo), hi = std::max(std::ceil(hi), lo + 1);
    else if (hi - lo < 1e-12 * std::max(1.0, std::fabs(hi))) lo -= 0.5, hi += 0.5;
    else {
      const double p = 0.04 * (hi - lo);
      lo -= p, hi += p;
    }
  };
  pad(a.xlo, a.xhi, spec.log_x);
  pad(a.ylo, a.yhi, spec.log_y);
  return a;
}

void draw_axes(cairo_t* cr, const Axes& a, const PlotSpec& spec) {
  const Ticks xt = spec.log_x ? decade_ticks(a.xlo, a.xhi) : linear_ticks(a.xlo, a.xhi, 7);
  const Ticks yt = spec.log_y ? decade_ticks(a.ylo, a.yhi) : linear_ticks(a.ylo, a.yhi, 6);
  cairo_set_line_width(cr, 1);
  cairo_set_font_size(cr, 12);
  auto at_x = [&](double v) { return a.left + (v - a.xlo) / (a.xhi - a.xlo) * a.width; };
  auto at_y = [&](double v) { return a.top + a.height - (v - a.ylo) / (a.yhi - a.ylo) * a.height; };
  for (size_t i = 0; i < yt.at.size(); ++i) {
    const double y = std::round(at_y(yt.at[i])) + 0.5;
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, a.left, y), cairo_line_to(cr, a.left + a.width, y), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    text(cr, a.left - 6, y + 4, yt.labels[i], 1);
  }
  for (size_t i = 0; i < xt.at.size(); ++i) {
    const double x = std::round(at_x(xt.at[i])) + 0.5;
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, x, a.top), cairo_line_to(cr, x, a.top + a.height), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
    text(cr, x, a.top + a.height + 16, xt.labels[i], 0.5);
  }
  // Minor ticks at 2..9 x 10^k on a log axis.
  cairo_set_source_rgb(cr, 0.4, 0.4, 0.4);
  if (spec.log_x)
    for (double d = a.xlo; d < a.xhi; d += 1)
      for (int m = 2; m < 10; ++m) {
        const double x = std::round(at_x(d + std::log10(m))) + 0.5;
        cairo_move_to(cr, x, a.top + a.height), cairo_line_to(cr, x, a.top + a.height - 4), cairo_stroke(cr);
      }
  if (spec.log_y)
    for (double d = a.ylo; d < a.yhi; d += 1)
      for (int m = 2; m < 10; ++m) {
        const double y = std::round(at_y(d + std::log10(m))) + 0.5;
        cairo_move_to(cr, a.left, y), cairo_line_to(cr, a.left + 4, y), cairo_stroke(cr);
      }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, std::round(a.left) + 0.5, std::round(a.top) + 0.5, std::round(a.width), std::round(a.height));
  cairo_stroke(cr);
  cairo_set_font_size(cr, 13);
  text(cr, a.left + a.width / 2, a.top + a.height + 36, spec.x_label, 0.5);
  cairo_save(cr);  // the y label, turned to read upwards
  cairo_translate(cr, 16, a.top + a.height / 2);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, spec.y_label, 0.5);
  cairo_restore(cr);
  if (!spec.title.empty()) {
    cairo_set_font_size(cr, 15);
    text(cr, a.left + a.width / 2, 22, spec.title, 0.5);
  }
}

void diamond(cairo_t* cr, double x, double y, double r) {
  cairo_move_to(cr, x, y - r), cairo_line_to(cr, x + r, y), cairo_line_to(cr, x, y + r), cairo_line_to(cr, x - r, y);
  cairo_close_path(cr);
}

void draw_series(cairo_t* cr, const Axes& a, const std::vector<PlotSeries>& series, const PlotSpec& spec) {
  cairo_save(cr);
  cairo_rectangle(cr, a.left, a.top, a.width, a.height);
  cairo_clip(cr);
  for (const PlotSpan& sp : spec.spans) {
    if (spec.log_x || !std::isfinite(sp.x0) || !std::isfinite(sp.x1)) continue;
    const double x0 = a.X(std::min(sp.x0, sp.x1)), x1 = a.X(std::max(sp.x0, sp.x1));
    cairo_set_source_rgb(cr, 0.90, 0.90, 0.93);
    cairo_rectangle(cr, x0, a.top, x1 - x0, a.height), cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.35, 0.35, 0.40);
    cairo_set_font_size(cr, 11);
    text(cr, x0 + 4, a.top + 14, sp.label, 0);
  }
  for (const PlotMark& m : spec.marks) {
    if (!std::isfinite(m.x) || (spec.log_x && m.x <= 0)) continue;
    const double x = a.X(m.x);
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    const double dash[] = {5, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1.2);
    cairo_move_to(cr, x, a.top), cairo_line_to(cr, x, a.top + a.height), cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_font_size(cr, 11);
    const bool room = x + 4 + text_width(cr, m.label) < a.left + a.width;  // else on the line's left
    text(cr, room ? x + 4 : x - 4, a.top + a.height - 6, m.label, room ? 0 : 1);
  }
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const auto& s : series) {
    colour(cr, s.colour);
    bool open = false;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!drawable(spec, s.x[i], s.y[i])) {
        open = false;
        continue;
      }
      const double x = a.X(s.x[i]), y = a.Y(s.y[i]);
      if (s.markers_only) {
        diamond(cr, x, y, 7);
        cairo_fill_preserve(cr);
        cairo_set_source_rgb(cr, 0, 0, 0), cairo_set_line_width(cr, 1), cairo_stroke(cr);
        colour(cr, s.colour);
      } else if (open) {
        cairo_line_to(cr, x, y);
      } else {
        cairo_move_to(cr, x, y), open = true;
      }
    }
    if (!s.markers_only) cairo_set_line_width(cr, 2), cairo_stroke(cr);
  }
  cairo_restore(cr);
}

// Where each legend entry goes: in rows under the axes' labels, left to right, a new row when
// the next would pass the picture's right edge.
std::vector<std::pair<double, double>> legend_places(cairo_t* cr, const std::vector<PlotSeries>& series, double left, double right,
                                                     double top) {
  cairo_set_font_size(cr, 12);
  std::vector<std::pair<double, double>> at;
  double x = left, y = top;
  for (const auto& s : series) {
    const double w = text_width(cr, s.label) + 46;
    if (x > left && x + w > right) x = left, y += 20;
    at.push_back({x, y});
    x += w;
  }
  return at;
}

void draw_legend(cairo_t* cr, const std::vector<PlotSeries>& series, const std::vector<std::pair<double, double>>& at) {
  cairo_set_font_size(cr, 12);
  for (size_t i = 0; i < series.size(); ++i) {
    const double x = at[i].first, y = at[i].second;
    colour(cr, series[i].colour);
    if (series[i].markers_only) {
      diamond(cr, x + 10, y - 4, 5);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, 2.5);
      cairo_move_to(cr, x, y - 4), cairo_line_to(cr, x + 20, y - 4), cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, x + 26, y, series[i].label);
  }
}

}  // namespace

std::array<float, 3> plot_colour(int i) {
  static const std::array<float, 3> c[] = {{0.12f, 0.47f, 0.71f}, {1.0f, 0.5f, 0.05f}, {0.17f, 0.63f, 0.17f},
                                           {0.84f, 0.15f, 0.16f}, {0.58f, 0.4f, 0.74f}, {0.55f, 0.34f, 0.29f},
                                           {0.89f, 0.47f, 0.76f}, {0.5f, 0.5f, 0.5f}};
  return c[size_t(i) % (sizeof c / sizeof c[0])];
}

Video plot_lines(const std::vector<PlotSeries>& series, const PlotSpec& spec) {
  if (spec.width < 200 || spec.height < 150)
    bad_input("plot: " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " is too small (at least 200x150)");
  Axes a = data_range(series, spec);
  Picture pic(spec.width, spec.height);
  cairo_t* cr = pic.cr.get();
  // The legend's rows under the axes set the bottom margin.
  a.left = 70, a.top = spec.title.empty() ? 16 : 36;
  a.width = std::max(40.0, spec.width - a.left - 20.0);
  std::vector<std::pair<double, double>> at = legend_places(cr, series, a.left, spec.width - 10.0, 0);
  const double rows = at.empty() ? 0 : at.back().second / 20 + 1;
  a.height = std::max(40.0, spec.height - a.top - 52.0 - 20 * rows);
  for (auto& p : at) p.second += a.top + a.height + 62;
  draw_axes(cr, a, spec);
  draw_series(cr, a, series, spec);
  draw_legend(cr, series, at);
  return pic.video();
}

namespace {

// Time as a colour: viridis-like, from dark blue (frame 0) through green to yellow.
std::array<float, 3> time_colour(double t) {
  const double k[5][3] = {{0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38}, {0.99, 0.91, 0.14}};
  const double u = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(3, int(u));
  const double f = u - i;
  return std::array<float, 3>{float(k[i][0] + f * (k[i + 1][0] - k[i][0])), float(k[i][1] + f * (k[i + 1][1] - k[i][1])),
                              float(k[i][2] + f * (k[i + 1][2] - k[i][2]))};
}

// Where the track picture's image sits: its top-left corner and zoom.
struct TrackFrame {
  double left = 0, top = 0, zoom = 1;
  int W = 0, H = 0;
};

// The background, nearest-neighbour, grey or colour.
void draw_background(cairo_t* cr, const Video& background, float scale, const TrackFrame& f) {
  const Shape& s = background.shape;
  Surface img(cairo_image_surface_create(CAIRO_FORMAT_RGB24, s.width, s.height), &cairo_surface_destroy);
  unsigned char* d = cairo_image_surface_get_data(img.get());
  const int stride = cairo_image_surface_get_stride(img.get());
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      uint32_t rgb[3];
      for (int c = 0; c < 3; ++c) {
        const float v = std::clamp(background.at(0, s.channels == 3 ? c : 0, y, x) * scale, 0.f, 1.f);
        rgb[c] = uint32_t(std::lround(v * 255));
      }
      const uint32_t p = (rgb[0] << 16) | (rgb[1] << 8) | rgb[2];
      std::memcpy(d + size_t(y) * stride + size_t(x) * 4, &p, 4);
    }
  cairo_surface_mark_dirty(img.get());
  cairo_save(cr);
  cairo_translate(cr, f.left, f.top);
  cairo_scale(cr, f.zoom, f.zoom);
  cairo_set_source_surface(cr, img.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);
}

// Each track's segments, coloured by the frame they start at.
void draw_track_lines(cairo_t* cr, const std::vector<Track>& tracks, int frames, const TrackFrame& f) {
  const double span = std::max(1, frames - 1);
  cairo_set_line_width(cr, 2);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const Track& t : tracks)
    for (size_t i = 0; i + 1 < std::min(t.x.size(), t.y.size()); ++i) {
      if (!std::isfinite(t.x[i]) || !std::isfinite(t.y[i]) || !std::isfinite(t.x[i + 1]) || !std::isfinite(t.y[i + 1])) continue;
      colour(cr, time_colour((double(i) + 0.5) / span));
      cairo_move_to(cr, f.left + (t.x[i] + 0.5) * f.zoom, f.top + (t.y[i] + 0.5) * f.zoom);
      cairo_line_to(cr, f.left + (t.x[i + 1] + 0.5) * f.zoom, f.top + (t.y[i + 1] + 0.5) * f.zoom);
      cairo_stroke(cr);
    }
}

// A vertical label centred on (x, y).
void vertical_text(cairo_t* cr, double x, double y, const std::string& s) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, s, 0.5);
  cairo_restore(cr);
}

// Axes in pixels around the image.
void draw_pixel_axes(cairo_t* cr, const Shape& s, const TrackFrame& f) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, f.left - 0.5, f.top - 0.5, f.W + 1, f.H + 1);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 11);
  const Ticks xt = linear_ticks(0, s.width, 5), yt = linear_ticks(0, s.height, 5);
  for (size_t i = 0; i < xt.at.size(); ++i)
    if (xt.at[i] <= s.width) text(cr, f.left + xt.at[i] * f.zoom, f.top + f.H + 14, xt.labels[i], 0.5);
  for (size_t i = 0; i < yt.at.size(); ++i)
    if (yt.at[i] <= s.height) text(cr, f.left - 5, f.top + yt.at[i] * f.zoom + 4, yt.labels[i], 1);
  cairo_set_font_size(cr, 12);
  text(cr, f.left + f.W / 2.0, f.top + f.H + 32, "x (pixels)", 0.5);
  vertical_text(cr, 14, f.top + f.H / 2.0, "y (pixels)");
}

// The colour bar for frames 0 .. frames - 1, right of the image.
void draw_frame_bar(cairo_t* cr, int frames, const TrackFrame& f) {
  const double bx = f.left + f.W + 16, bw = 14;
  for (int y = 0; y < f.H; ++y) {
    colour(cr, time_colour(1.0 - double(y) / std::max(1, f.H - 1)));
    cairo_rectangle(cr, bx, f.top + y, bw, 1);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, bx - 0.5, f.top - 0.5, bw + 1, f.H + 1);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 11);
  text(cr, bx + bw + 4, f.top + 9, std::to_string(frames - 1));
  text(cr, bx + bw + 4, f.top + f.H, "0");
  vertical_text(cr, bx + bw + 18, f.top + f.H / 2.0, "frame");
}

}  // namespace

Video plot_tracks(const Video& background, float scale, const std::vector<Track>& tracks, int frames, const std::string& title) {
  const Shape& s = background.shape;
  TrackFrame f;
  // The image at a size that reads well: at least 360 px on its longer side.
  f.zoom = std::max(1.0, std::floor(360.0 / std::max(s.height, s.width)));
  f.W = int(s.width * f.zoom), f.H = int(s.height * f.zoom), f.left = 56, f.top = title.empty() ? 14 : 34;
  const int bar = 70;
  Picture pic(int(f.left) + f.W + bar + 10, int(f.top) + f.H + 44);
  cairo_t* cr = pic.cr.get();
  draw_background(cr, background, scale, f);
  draw_track_lines(cr, tracks, frames, f);
  draw_pixel_axes(cr, s, f);
  draw_frame_bar(cr, frames, f);
  if (!title.empty()) {
    cairo_set_font_size(cr, 14);
    text(cr, f.left + f.W / 2.0, 22, title, 0.5);
  }
  return pic.video();
}

}  // namespace stinr
