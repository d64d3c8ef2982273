#pragma once
// Dense motion fields and what is derived from them, without I/O. A field is a Video of
// frames x 2 x H x W: channel 0 the x and channel 1 the y displacement, in pixels, at each
// pixel centre.
//   canonical field (the INR's Motion MLP): pixel p of frame f shows the reference object at
//     p + d_f(p); the object's coordinates are the model's own, shared by the frames it fits.
//   reference field (simulate's gt/motion_*.npy, and what reconstruct writes): pixel p of frame
//     f shows the scene point that frame `ref` shows at p + D_f(p).
// The two are related by solving q + d_ref(q) = p + d_f(p) for q (D_f(p) = q - p).
#include <vector>

#include "core/video.hpp"

namespace stinr {

// The point q with q + d(q) = c, for one frame's field (dx, dy planes of H x W, bilinear
// between pixel centres, clamped at the border): Newton's method from q = c - d(c) (the
// Jacobian from differences of the field), so object coordinates at any scale invert, not only
// those where the fixed-point iteration q <- c - d(q) contracts. `iterations` steps at most.
void invert_displacement(const float* dx, const float* dy, int height, int width, float cx, float cy, float& qx,
                         float& qy, int iterations = 30);

// The inverse of one frame's map q -> q + d(q) (dx, dy planes of H x W), robust where that map
// is not one-to-one (a smooth field fitted to a moving object over a still background can fold
// the background): Newton's method (invert_displacement) from three starts (q = c - d(c), the
// caller's preferred point, and the nearest of a coarse grid of the map's values to c); of the
// solutions that reach c within kSolvedPx, the one nearest the preferred point (the least
// motion), else the closest. The grid is computed once per field.
constexpr float kSolvedPx = 0.05f;
class FieldInverse {
 public:
  FieldInverse(const float* dx, const float* dy, int height, int width);
  void solve(float cx, float cy, float prefer_x, float prefer_y, float& qx, float& qy) const;

 private:
  const float *dx_, *dy_;
  int h_, w_;
  std::vector<float> gx_, gy_, mx_, my_;  // coarse grid points and where the map sends them
};

// The field sampled at (x, y) pixels (bilinear, clamped): 2 values.
void sample_displacement(const float* dx, const float* dy, int height, int width, float x, float y, float& ox,
                         float& oy);

// The reference field, relative to frame `ref`, of a canonical field (each pixel's solution by
// FieldInverse, preferring the pixel itself).
Video reference_field(const Video& canonical, int ref);

// Tracks of material points: the positions, in every frame, of the points that frame `ref`
// shows at xy (pixels, x then y per point). Result: per frame, 2 floats per point.
std::vector<std::vector<float>> track_points(const Video& canonical, int ref, const std::vector<float>& xy);

// The mean endpoint error |estimate - truth| in pixels over the pixels where mask is true
// (frames x H x W, frame-major), and the count of those pixels. Frames where the mask is empty
// count nothing.
struct EndpointError {
  double mean_px = 0;
  long pixels = 0;
};
EndpointError endpoint_error(const Video& estimate, const Video& truth, const std::vector<bool>& mask);

// The endpoint error of an estimated reference field against the true one on the object: the
// pixels of frames 1.. where the truth (frames x channels x H x W, mean over channels) is
// brighter than kObjectBright of its maximum over the video. zero_px: the same mean for an
// estimate of no motion (|truth field|), the score to beat.
constexpr float kObjectBright = 0.2f;
struct ObjectMotionError {
  EndpointError estimate;
  double zero_px = 0;
};
ObjectMotionError object_motion_error(const Video& estimate, const Video& truth_field, const Video& truth_frames);

}  // namespace stinr
