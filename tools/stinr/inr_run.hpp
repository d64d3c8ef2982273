#pragma once
// The INR for the commands that run it (reconstruct, demo): options, the output scale,
// windows over long videos, progress, and the motion trajectories (CSV and picture).
#include <string>

#include "backend/backend.hpp"
#include "core/video.hpp"
#include "inr/inr.hpp"

namespace stinr::cli {

struct InrSpec {
  std::string preset = "paper";
  int iters = -1;            // < 0: the default for the preset
  int frames_per_step = -1;  // < 0: the preset's
  int window = 0;            // frames reconstructed jointly (0 = all); longer videos slide
  int enc_max_freq = -1;     // cycles across the image at the highest level, a power of 2; < 0: default
  uint64_t seed = 1;
  float lr_object = -1, lr_motion = -1;  // < 0: the preset's
  float lr_decay = -1, ema = -1;         // < 0: the preset's
  int t_levels = -1, motion_xy_levels = -1;  // < 0: the preset's
  float coarse_to_fine = -1;  // < 0: the preset's
  std::string output = "";  // sigmoid | relu | squareplus; "" = the preset's
  bool progress = true;
};

struct InrResult {
  Video rec;
  double seconds = 0, seconds_per_step = 0, final_loss = 0;  // final_loss: the last batch's mean squared error
  double residual = 0;  // 1/2 ||A x - y||^2 over every frame
  size_t parameters = 0;
  int steps = 0, windows = 0;
  InrConfig config;                           // of the last window
  std::vector<std::vector<float>> positions;  // per frame: (x, y) in pixels of each tracked point
  int grid = 0;                               // tracked points per side
};

// psf: sum 1 per channel; meas: scaled to a maximum of 1 (as the baselines).
InrResult run_inr(Backend& be, const Video& psf, const Video& meas, const InrSpec& spec);

// trajectories.csv (point, frame, x, y, dx, dy in pixels) and trajectories.png (the points'
// paths coloured by time over the first frame in grey and the last in magenta).
void write_trajectories(const std::string& dir, const InrResult& r);

}  // namespace stinr::cli
