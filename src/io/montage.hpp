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

// Tiles must share height and channel count (1 or 3; grey tiles beside RGB ones are expanded).
void write_montage(const std::string& path, const std::vector<Tile>& tiles, int gutter = 4);

}  // namespace stinr
