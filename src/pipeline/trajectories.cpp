// Tracks of material points through an INR result's motion (pipeline/inr_run.hpp).
#include <algorithm>
#include <cmath>

#include "inr/motion_field.hpp"
#include "pipeline/inr_run.hpp"

namespace stinr::pipeline {

Trajectories trajectories(const InrResult& r) {
  const Shape& s = r.rec.shape;
  Trajectories t;
  const int step = std::max(2, int(std::lround(std::max(s.height, s.width) / 16.0)));
  for (int y = step / 2; y < s.height; y += step)
    for (int x = step / 2; x < s.width; x += step) t.start.push_back(float(x) + 0.5f), t.start.push_back(float(y) + 0.5f);
  const size_t P = t.start.size() / 2;
  t.positions.resize(size_t(s.frames));
  const int window = std::max(1, r.window);
  for (int f0 = 0; f0 < s.frames; f0 += window) {
    const int n = std::min(window, s.frames - f0);
    // Brightness (mean over channels) of the window's first frame, against its maximum.
    float peak = 0;
    std::vector<float> grey(s.plane(), 0.f);
    for (int c = 0; c < s.channels; ++c)
      for (size_t i = 0; i < s.plane(); ++i) grey[i] += r.rec.plane(f0, c)[i] / float(s.channels);
    for (float g : grey) peak = std::max(peak, g);
    for (size_t p = 0; p < P; ++p) {
      const size_t i = size_t(t.start[2 * p + 1]) * size_t(s.width) + size_t(t.start[2 * p]);
      t.on_object.push_back(peak > 0 && grey[i] > kOnObject * peak);
    }
    const auto tracks = track_points(r.motion.frames(f0, n), 0, t.start);
    for (int f = 0; f < n; ++f) t.positions[size_t(f0 + f)] = tracks[size_t(f)];
  }
  return t;
}

}  // namespace stinr::pipeline
