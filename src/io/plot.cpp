#include "io/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "core/error.hpp"
#include "io/plot_draw.hpp"

namespace stinr {
namespace {

using namespace plot_draw;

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
  vertical_text(cr, 16, a.top + a.height / 2, spec.y_label);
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

}  // namespace stinr
