#include "io/montage.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "io/image_io.hpp"

namespace stinr {

void write_montage(const std::string& path, const std::vector<Tile>& tiles, int gutter) {
  if (tiles.empty()) bad_input("montage: no tiles");
  const int H = tiles[0].video->shape.height;
  int W = 0, C = 1;
  for (const Tile& t : tiles) {
    if (t.video->shape.height != H) bad_input("montage: tiles differ in height");
    W += t.video->shape.width + gutter;
    C = std::max(C, t.video->shape.channels);
  }
  W -= gutter;
  Video m(Shape{1, C, H, W}, 1.f);
  int x0 = 0;
  for (const Tile& t : tiles) {
    const Video& v = *t.video;
    float scale = t.scale;
    if (scale <= 0) {
      float mx = 0;
      for (int c = 0; c < v.shape.channels; ++c)
        for (size_t i = 0; i < v.shape.plane(); ++i) mx = std::max(mx, v.plane(t.frame, c)[i]);
      scale = mx > 0 ? 1.f / mx : 1.f;
    }
    for (int c = 0; c < C; ++c)
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < v.shape.width; ++x)
          m.at(0, c, y, x0 + x) = v.at(t.frame, std::min(c, v.shape.channels - 1), y, x) * scale;
    x0 += v.shape.width + gutter;
  }
  write_png(path, m, 0, 8, 1.f);
}

}  // namespace stinr
