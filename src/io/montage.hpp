#pragma once
// Side-by-side pictures: tiles of equal height, each scaled to its own maximum (or a given
// scale), separated by a white gutter, written as an 8-bit PNG.
#include <string>
#include <vector>

#include "core/video.hpp"

namespace stinr {

struct Tile {
  const Video* video;
  int frame = 0;
  float scale = 0;  // 0: 1 / max of the tile
};

// Tiles in rows: each inner vector is a row, left to right; rows are stacked top to bottom and
// may differ in width (the rest is white). Tiles of one row share their height; grey tiles
// beside RGB ones are expanded. Values in [0, 1] after scaling.
Video compose_montage(const std::vector<std::vector<Tile>>& rows, int gutter = 4);
// One row of tiles, written as an 8-bit PNG.
void write_montage(const std::string& path, const std::vector<Tile>& tiles, int gutter = 4);

}  // namespace stinr
