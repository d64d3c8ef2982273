// plot_tracks (io/plot.hpp): tracks of points over an image, coloured by frame, on cairo.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/plot.hpp"
#include "io/plot_draw.hpp"

namespace stinr {

namespace {

using namespace plot_draw;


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
