// The INR's configuration: the named presets, hash grids (GridConfig) and the widths of the
// MLPs' inputs, which the constructor, the memory estimate and the benchmarks share.
#include <algorithm>
#include <cmath>

#include "core/settings.hpp"
#include "inr/inr.hpp"

namespace stinr {

InrConfig inr_preset(const std::string& name) {
  InrConfig c;
  if (name == "paper") return c;
  if (name == "medium") {
    c.object_width = 128, c.object_depth = 4;
    return c;
  }
  if (name == "small") {
    c.motion_width = 32, c.object_width = 64, c.object_depth = 4;
    return c;
  }
  if (name == "tiny") {
    c.motion_width = 16, c.object_width = 32, c.object_depth = 2;
    return c;
  }
  if (name == "fast") {
    c.motion_width = 32, c.object_width = 64, c.object_depth = 2;
    c.object_grid = grid_to(16);
    c.iterations = 2000;  // at most: the fast preset stops on its held-out loss (pipeline/inr_run)
    return c;
  }
  bad_setting("preset", "'" + name + "'", "expected auto (the plan's), fast, paper, medium, small or tiny");
}

int GridConfig::finest() const {
  return levels > 0 ? int(grid_params(*this, 1, 2).resolution(uint32_t(levels - 1))) : 0;
}

GridConfig grid_to(int finest) {
  GridConfig g;
  g.base = std::max(1, std::min(4, finest));
  const double ratio = double(std::max(finest, g.base)) / g.base;
  g.levels = 1 + int(std::ceil(std::log(ratio) / std::log(1.5) - 1e-9));
  // The growth that reaches `finest` at the last level, nudged up so the float products do.
  g.growth = g.levels > 1 ? float(std::pow(ratio, 1.0 / (g.levels - 1)) * (1 + 1e-6)) : 1.f;
  return g;
}

HashEncodeParams grid_params(const GridConfig& g, uint32_t n, uint32_t dims, float alpha) {
  return {n, dims, uint32_t(g.levels), uint32_t(g.features), uint32_t(g.log2_size), uint32_t(g.base), g.growth, alpha, 0};
}

uint32_t motion_input_width(const InrConfig& c) {
  if (c.motion_grid.on()) return uint32_t(c.motion_grid.levels * c.motion_grid.features);
  return 2 * (1 + 2 * uint32_t(c.motion_xy_levels)) + (1 + 2 * uint32_t(c.t_levels));
}

uint32_t object_input_width(const InrConfig& c) {
  if (c.object_grid.on()) return uint32_t(c.object_grid.levels * c.object_grid.features);
  return 2 * (1 + 2 * uint32_t(c.enc_levels));
}

size_t grid_floats(const InrConfig& c) {
  return (c.motion && c.motion_grid.on() ? grid_params(c.motion_grid, 1, 3).params() : 0) +
         (c.object_grid.on() ? grid_params(c.object_grid, 1, 2).params() : 0);
}

}  // namespace stinr
