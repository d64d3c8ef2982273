#include "io/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "io/font5x7.hpp"

namespace stinr {
namespace {

struct Canvas {
  Video img;
  int w, h;
  Canvas(int width, int height) : img(Shape{1, 3, height, width}, 1.f), w(width), h(height) {}
  void put(int x, int y, const std::array<float, 3>& c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    for (int k = 0; k < 3; ++k) img.at(0, k, y, x) = c[size_t(k)];
  }
  void line(double x0, double y0, double x1, double y1, const std::array<float, 3>& c, int thick = 1) {
    const int n = std::max(1, int(std::ceil(std::max(std::fabs(x1 - x0), std::fabs(y1 - y0)))));
    for (int i = 0; i <= n; ++i) {
      const double a = double(i) / n;
      const int x = int(std::lround(x0 + a * (x1 - x0))), y = int(std::lround(y0 + a * (y1 - y0)));
      for (int dy = 0; dy < thick; ++dy)
        for (int dx = 0; dx < thick; ++dx) put(x + dx - thick / 2, y + dy - thick / 2, c);
    }
  }
  // Text with its top-left at (x, y), scale s; returns the width drawn.
  int text(int x, int y, const std::string& s, const std::array<float, 3>& c, int scale = 1) {
    int cx = x;
    for (char ch : s) {
      if (const uint8_t* g = font::glyph(ch))
        for (int r = 0; r < 7; ++r)
          for (int b = 0; b < 5; ++b)
            if (g[r] & (0x10 >> b))
              for (int sy = 0; sy < scale; ++sy)
                for (int sx = 0; sx < scale; ++sx) put(cx + b * scale + sx, y + r * scale + sy, c);
      cx += 6 * scale;
    }
    return cx - x;
  }
  static int text_width(const std::string& s, int scale = 1) { return int(s.size()) * 6 * scale; }
};

std::string tick_label(double v) {
  char b[32];
  if (std::fabs(v) >= 1000 || (std::fabs(v) < 0.01 && v != 0)) std::snprintf(b, sizeof b, "%.0e", v);
  else std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// Ticks at 1, 2 or 5 x 10^k covering [lo, hi], about `want` of them.
std::vector<double> nice_ticks(double lo, double hi, int want) {
  const double raw = (hi - lo) / std::max(1, want);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) { step = m * mag; break; }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::fabs(v) < 1e-12 * step ? 0 : v);
  return t;
}

}  // namespace

std::array<float, 3> plot_colour(int i) {
  static const std::array<float, 3> c[] = {{0.12f, 0.47f, 0.71f}, {1.0f, 0.5f, 0.05f}, {0.17f, 0.63f, 0.17f},
                                           {0.84f, 0.15f, 0.16f}, {0.58f, 0.4f, 0.74f}, {0.55f, 0.34f, 0.29f},
                                           {0.89f, 0.47f, 0.76f}, {0.5f, 0.5f, 0.5f}};
  return c[size_t(i) % (sizeof c / sizeof c[0])];
}

namespace {

bool drawable(const PlotSpec& spec, double x, double y) { return std::isfinite(x) && std::isfinite(y) && (!spec.log_x || x > 0); }

// The plotting area and the data range it shows (log10 of x on a log axis), with the maps from
// data to pixels.
struct Axes {
  const PlotSpec& spec;
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  int left = 64, right = 16, top = 16, bottom = 46, pw = 0, ph = 0;

  Axes(const std::vector<PlotSeries>& series, const PlotSpec& sp) : spec(sp) {
    for (const auto& s : series)
      for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
        if (drawable(spec, s.x[i], s.y[i])) {
          const double x = spec.log_x ? std::log10(s.x[i]) : s.x[i];
          xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, s.y[i]), yhi = std::max(yhi, s.y[i]);
        }
    if (!(xlo <= xhi)) bad_input("plot: no series has a point to draw");
    if (spec.log_x) xlo = std::floor(xlo), xhi = std::max(std::ceil(xhi), xlo + 1);
    else if (xhi - xlo < 1e-12) xlo -= 0.5, xhi += 0.5;
    if (yhi - ylo < 1e-12) ylo -= 0.5, yhi += 0.5;
    const double ypad = 0.05 * (yhi - ylo);
    ylo -= ypad, yhi += ypad;
    top = spec.title.empty() ? 16 : 34;
    pw = spec.width - left - right, ph = spec.height - top - bottom;
  }
  double X(double x) const { return left + (((spec.log_x ? std::log10(x) : x) - xlo) / (xhi - xlo)) * pw; }
  double Y(double y) const { return top + ph - ((y - ylo) / (yhi - ylo)) * ph; }
};

const std::array<float, 3> kBlack{0, 0, 0}, kGrid{0.88f, 0.88f, 0.88f}, kGrey{0.3f, 0.3f, 0.3f};

// Grid, ticks, frame, title and labels.
void draw_axes(Canvas& cv, const Axes& ax) {
  const PlotSpec& spec = ax.spec;
  const int left = ax.left, top = ax.top, pw = ax.pw, ph = ax.ph;
  for (double t : nice_ticks(ax.ylo, ax.yhi, 6)) {
    const double y = ax.Y(t);
    cv.line(left, y, left + pw, y, kGrid);
    const std::string l = tick_label(t);
    cv.text(left - 6 - Canvas::text_width(l), int(y) - 3, l, kGrey);
  }
  std::vector<double> xt;
  if (spec.log_x) for (double d = ax.xlo; d <= ax.xhi + 1e-9; d += 1) xt.push_back(std::pow(10.0, d));
  else xt = nice_ticks(ax.xlo, ax.xhi, 7);
  for (double t : xt) {
    const double x = ax.X(t);
    cv.line(x, top, x, top + ph, kGrid);
    const std::string l = tick_label(t);
    cv.text(int(x) - Canvas::text_width(l) / 2, top + ph + 6, l, kGrey);
  }
  if (spec.log_x)  // minor ticks at 2..9 x 10^k
    for (double d = ax.xlo; d < ax.xhi; d += 1)
      for (int m = 2; m < 10; ++m) {
        const double x = ax.X(m * std::pow(10.0, d));
        cv.line(x, top + ph - 4, x, top + ph, kGrey);
      }
  cv.line(left, top, left, top + ph, kBlack);
  cv.line(left, top + ph, left + pw, top + ph, kBlack);
  cv.line(left, top, left + pw, top, kBlack);
  cv.line(left + pw, top, left + pw, top + ph, kBlack);
  if (!spec.title.empty()) cv.text(left + (pw - Canvas::text_width(spec.title, 2)) / 2, 8, spec.title, kBlack, 2);
  cv.text(left + (pw - Canvas::text_width(spec.x_label)) / 2, spec.height - 16, spec.x_label, kBlack);
  // The y label, written vertically one character under another at the left edge.
  for (size_t i = 0; i < spec.y_label.size(); ++i)
    cv.text(4, top + ph / 2 - int(spec.y_label.size()) * 4 + int(i) * 8, std::string(1, spec.y_label[i]), kBlack);
}

// Each series as a line through its points, or as diamond markers.
void draw_series(Canvas& cv, const Axes& ax, const std::vector<PlotSeries>& series) {
  for (const auto& s : series) {
    bool have = false;
    double px = 0, py = 0;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!drawable(ax.spec, s.x[i], s.y[i])) { have = false; continue; }
      const double x = ax.X(s.x[i]), y = ax.Y(s.y[i]);
      if (s.markers_only) {
        for (int d = -6; d <= 6; ++d) {
          const int w = 6 - std::abs(d);
          cv.line(x - w, y + d, x + w, y + d, s.colour);
        }
        cv.line(x - 7, y, x, y - 7, kBlack), cv.line(x, y - 7, x + 7, y, kBlack);
        cv.line(x + 7, y, x, y + 7, kBlack), cv.line(x, y + 7, x - 7, y, kBlack);
      } else {
        if (have) cv.line(px, py, x, y, s.colour, 2);
        cv.line(x - 2, y, x + 2, y, s.colour, 2);
      }
      have = true, px = x, py = y;
    }
  }
}

// The legend, at the bottom right inside the axes.
void draw_legend(Canvas& cv, const Axes& ax, const std::vector<PlotSeries>& series) {
  int lw = 0;
  for (const auto& s : series) lw = std::max(lw, Canvas::text_width(s.label));
  const int lh = 12 * int(series.size()) + 8, lx = ax.left + ax.pw - lw - 40, ly = ax.top + ax.ph - lh - 8;
  for (int y = ly; y < ly + lh; ++y) cv.line(lx, y, lx + lw + 32, y, {1, 1, 1});
  cv.line(lx, ly, lx + lw + 32, ly, kGrey), cv.line(lx, ly + lh, lx + lw + 32, ly + lh, kGrey);
  cv.line(lx, ly, lx, ly + lh, kGrey), cv.line(lx + lw + 32, ly, lx + lw + 32, ly + lh, kGrey);
  for (size_t i = 0; i < series.size(); ++i) {
    const int y = ly + 8 + 12 * int(i);
    if (series[i].markers_only)
      for (int d = -3; d <= 3; ++d) cv.line(lx + 12 - (3 - std::abs(d)), y + 3 + d, lx + 12 + (3 - std::abs(d)), y + 3 + d, series[i].colour);
    else
      cv.line(lx + 5, y + 3, lx + 20, y + 3, series[i].colour, 2);
    cv.text(lx + 26, y, series[i].label, kBlack);
  }
}

}  // namespace

Video plot_lines(const std::vector<PlotSeries>& series, const PlotSpec& spec) {
  if (spec.width < 200 || spec.height < 150) bad_input("plot: " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " is too small (at least 200x150)");
  const Axes ax(series, spec);
  Canvas cv(spec.width, spec.height);
  draw_axes(cv, ax);
  draw_series(cv, ax, series);
  draw_legend(cv, ax, series);
  return std::move(cv.img);
}

}  // namespace stinr
