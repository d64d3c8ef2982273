#pragma once
// Line plots as pictures (RGB Video, values on [0, 1]) for benchmark figures and loss curves,
// drawn with cairo (antialiased lines and text in the system's sans font): axes with tick labels
// (linear ticks at 1, 2, 5 x 10^k; log axes by decades), one polyline per series (or markers
// only), marked x positions, shaded x spans, a legend beside the axes. No file I/O: write the result with
// write_png. Also a track picture: paths over an image, coloured by time, with a colour bar.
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

// A vertical line at x with its label (the step an INR kept, a window's start).
struct PlotMark {
  double x = 0;
  std::string label;
};

// A shaded stretch of x from x0 to x1 with its label (a warm start before the fit's steps).
struct PlotSpan {
  double x0 = 0, x1 = 0;
  std::string label;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  bool log_x = false;  // decades on x (every x must be > 0)
  int width = 760, height = 500;
  bool log_y = false;  // decades on y (every y must be > 0)
  std::vector<PlotMark> marks;
  std::vector<PlotSpan> spans;  // linear x only (skipped on a log x axis)
};

// Non-finite values (and values <= 0 on a log axis) are skipped. BadInput when no series has a
// plottable point or the size is below 200 x 150.
Video plot_lines(const std::vector<PlotSeries>& series, const PlotSpec& spec);

// Distinct colours for series i = 0, 1, ...
std::array<float, 3> plot_colour(int i);

// Tracks over an image: `background` (one frame, 1 or 3 channels, shown at `scale`, clipped to
// [0, 1]) with each track's points (x, y in pixels, one per frame, NaN where it has none) joined
// by lines coloured by frame, axes in pixels and a colour bar for the frame. `frames`: the
// colour bar's range (frame 0 to frames - 1).
struct Track {
  std::vector<double> x, y;
};
Video plot_tracks(const Video& background, float scale, const std::vector<Track>& tracks, int frames, const std::string& title);

}  // namespace stinr
