#pragma once
// The arithmetic of one INR step, counted from its model (the benchmarks' FLOP rate, `stinr
// bench step`): both MLPs forward and backward (3x a forward pass: the data and the weight
// gradients), the hash grids' lookups, and the forward model's FFTs and spectral products, per
// frame of the step. A model of the work, not a count of the instructions run.
#include "inr/inr.hpp"

namespace stinr {

double inr_step_flops(const InrConfig& cfg, int height, int width, int frames_per_step);

}  // namespace stinr
