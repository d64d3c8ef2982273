#pragma once
// The INR's output range: the ceiling of its sigmoid-shaped output map, estimated from a
// per-frame reconstruction, and how much of a fit sits at it (the driver widens it then:
// pipeline/inr_run.cpp). No I/O.
#include "core/video.hpp"

namespace stinr {

// The output activation's scale (the sigmoid-shaped map's ceiling) from a quick reconstruction
// of the same data, frame by frame (the driver uses the warm start's FISTA-TV frames, or 50
// FISTA-TV iterations per frame): 1.5 x the largest of its frames' 99.9th percentiles after a
// 3x3 median filter, so the brightest thing in any frame fits the activation's range whatever
// the data's scale, a moving object is not dimmed as it is in the mean of the frames, and the
// noise spikes of a noisy frame do not lift the ceiling far above the scene.
float output_scale_from(const Video& estimate);
// The fraction of values at the ceiling (at least kCeilingLevel x `ceiling`, where the
// sigmoid-shaped map's slope has fallen below a quarter of its largest: values there are
// compressed, a bright object's texture flattened): above kCeilingFraction the driver widens the
// ceiling by kWidening and fits again, at most kMaxWidenings times, and says so.
constexpr float kCeilingLevel = 0.9f;
double at_ceiling(const Video& v, float ceiling);
constexpr double kCeilingFraction = 1e-3;
constexpr float kWidening = 1.5f;
constexpr int kMaxWidenings = 3;

}  // namespace stinr
