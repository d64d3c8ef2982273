#include "io/montage.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "io/image_io.hpp"

namespace stinr {

Video compose_montage(const std::vector<std::vector<Tile>>& rows, int gutter) {
  if (rows.empty()) bad_input("montage: no tiles");
  int W = 0, H = 0, C = 1;
  for (const auto& row : rows) {
    if (row.empty()) bad_input("montage: an empty row");
    int w = -gutter;
    for (const Tile& t : row) {
      if (t.video->shape.height != row[0].video->shape.height) bad_input("montage: the tiles of a row must be the same height; this row has " +
                  std::to_string(row[0].video->shape.height) + " and " + std::to_string(t.video->shape.height) + " pixels");
      w += t.video->shape.width + gutter;
      C = std::max(C, t.video->shape.channels);
    }
    W = std::max(W, w);
    H += row[0].video->shape.height + gutter;
  }
  H -= gutter;
  Video m(Shape{1, C, H, W}, 1.f);
  int y0 = 0;
  for (const auto& row : rows) {
    int x0 = 0;
    const int h = row[0].video->shape.height;
    for (const Tile& t : row) {
      const Video& v = *t.video;
      float scale = t.scale;
      if (scale <= 0) {
        float mx = 0;
        for (int c = 0; c < v.shape.channels; ++c)
          for (size_t i = 0; i < v.shape.plane(); ++i) mx = std::max(mx, v.plane(t.frame, c)[i]);
        scale = mx > 0 ? 1.f / mx : 1.f;
      }
      for (int c = 0; c < C; ++c)
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < v.shape.width; ++x)
            m.at(0, c, y0 + y, x0 + x) = v.at(t.frame, std::min(c, v.shape.channels - 1), y, x) * scale;
      x0 += v.shape.width + gutter;
    }
    y0 += h + gutter;
  }
  return m;
}

void write_montage(const std::string& path, const std::vector<Tile>& tiles, int gutter) {
  write_png(path, compose_montage({tiles}, gutter), 0, 8, 1.f);
}

}  // namespace stinr
