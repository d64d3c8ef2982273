#pragma once
// The drawing pieces io/plot.cpp (line plots) and io/plot_tracks.cpp (track pictures) share, on
// cairo: a white picture that becomes a Video, text anchored left, centre or right (or turned
// upwards), and axis ticks with labels. Internal to src/io.
#include <cairo.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/video.hpp"

namespace stinr::plot_draw {

using Surface = std::unique_ptr<cairo_surface_t, void (*)(cairo_surface_t*)>;
using Context = std::unique_ptr<cairo_t, void (*)(cairo_t*)>;

// A white picture to draw on (the system's sans font selected), and its pixels as a Video when
// done. Error OutOfResources when cairo cannot make it.
struct Picture {
  Surface surface;
  Context cr;
  Picture(int w, int h);
  Video video();
};

void colour(cairo_t* cr, const std::array<float, 3>& c);
double text_width(cairo_t* cr, const std::string& s);
// Text anchored at (x, y): ax 0 left, 0.5 centre, 1 right; y the baseline.
void text(cairo_t* cr, double x, double y, const std::string& s, double ax = 0);
// Text turned to read upwards, centred on (x, y) (an axis label).
void vertical_text(cairo_t* cr, double x, double y, const std::string& s);

// Tick positions and their labels.
struct Ticks {
  std::vector<double> at;
  std::vector<std::string> labels;
};
// Linear ticks at 1, 2 or 5 x 10^k covering [lo, hi], about `want`; their labels with the
// decimals the step needs, so no two read the same.
Ticks linear_ticks(double lo, double hi, int want);
// Decades 10^k over [lo, hi] (in log10): labelled 1e-3, 0.01, ... 100, 1e3.
Ticks decade_ticks(double lo, double hi);

}  // namespace stinr::plot_draw
