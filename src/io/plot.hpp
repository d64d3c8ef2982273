#pragma once
// Line plots as pictures (RGB Video, values on [0, 1]) for benchmark figures and loss curves:
// axes with tick labels, one polyline per series (or markers only), a legend. No file I/O:
// write the result with write_png.
#include <array>
#include <string>
#include <vector>

#include "core/video.hpp"

namespace stinr {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  std::array<float, 3> colour{0, 0, 0};
  bool markers_only = false;  // a point (or a few), drawn as large diamonds
};

struct PlotSpec {
  std::string title, x_label, y_label;
  bool log_x = false;  // decades on x (every x must be > 0)
  int width = 760, height = 500;
};

// Non-finite values (and x <= 0 on a log axis) are skipped. BadInput when no series has a
// plottable point or the size is below 200 x 150.
Video plot_lines(const std::vector<PlotSeries>& series, const PlotSpec& spec);

// Distinct colours for series i = 0, 1, ...
std::array<float, 3> plot_colour(int i);

}  // namespace stinr
