#include "inr/inr_flops.hpp"

#include <cmath>

#include "core/fft_size.hpp"

namespace stinr {

double inr_step_flops(const InrConfig& cfg, int H, int W, int frames_per_step) {
  // FLOPs of one point through an MLP (forward).
  auto mlp = [](double in, int depth, int width, double out) {
    return 2.0 * (in * width + (depth - 1.0) * width * width + double(width) * out);
  };
  const double motion_in = motion_input_width(cfg), object_in = object_input_width(cfg);
  const double per_point = (cfg.motion ? mlp(motion_in, cfg.motion_depth, cfg.motion_width, 2) : 0) +
                           mlp(object_in, cfg.object_depth, cfg.object_width, 1);
  // The forward model and its adjoint: two real FFTs each way on the padded grid and the products.
  const double ny = fft_size(2 * H - 1), nx = fft_size(2 * W - 1), N = nx * ny;
  const double model = 2 * (2 * 2.5 * N * std::log2(N) + 6 * (nx / 2 + 1) * ny);
  // A grid level: 2^dims corner weights and features forward, twice that backward (table and
  // coordinates), about 4 flops per corner and feature.
  auto grid = [](const GridConfig& g, int dims) { return g.on() ? 3.0 * 4 * g.levels * g.features * double(1 << dims) : 0.0; };
  const double per_grid = grid(cfg.object_grid, 2) + (cfg.motion ? grid(cfg.motion_grid, 3) : 0);
  return frames_per_step * ((3 * per_point + per_grid) * double(H) * W + model);
}

}  // namespace stinr
