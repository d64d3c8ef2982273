#include "io/plot_draw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/error.hpp"

namespace stinr::plot_draw {

Picture::Picture(int w, int h)
    : surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h), &cairo_surface_destroy), cr(cairo_create(surface.get()), &cairo_destroy) {
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) throw Error(ErrorKind::OutOfResources, "plot: cannot make a picture");
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

Video Picture::video() {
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

void colour(cairo_t* cr, const std::array<float, 3>& c) { cairo_set_source_rgb(cr, c[0], c[1], c[2]); }

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

void text(cairo_t* cr, double x, double y, const std::string& s, double ax) {
  cairo_move_to(cr, x - ax * text_width(cr, s), y);
  cairo_show_text(cr, s.c_str());
}

void vertical_text(cairo_t* cr, double x, double y, const std::string& s) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, s, 0.5);
  cairo_restore(cr);
}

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

}  // namespace stinr::plot_draw
