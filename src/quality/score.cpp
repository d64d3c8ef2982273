#include "quality/score.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "inr/motion_field.hpp"

namespace stinr::quality {

Quality quality_of(const Video& truth, const Video& rec) {
  const VideoMetrics m = evaluate(truth, rec, true);
  Quality q;
  q.psnr = m.psnr_mean, q.ssim = m.ssim_mean;
  q.psnr_still = m.static_region.psnr, q.psnr_moving = m.moving_region.psnr;
  q.still_px = m.static_region.pixels, q.moving_px = m.moving_region.pixels;
  return q;
}

MotionQuality motion_quality(const Video& est, const Video& tf, const Video& truth) {
  const Shape& t = truth.shape;
  if (!(est.shape == tf.shape) || tf.shape.frames != t.frames || tf.shape.channels != 2 || tf.shape.height != t.height ||
      tf.shape.width != t.width)
    bad_input("motion quality: the estimate (" + est.shape.str() + "), the true motion (" + tf.shape.str() +
              ") and the truth (" + t.str() + ") do not match");
  const size_t P = t.plane();
  // The object: the truth's mean over channels above kObjectBright of its maximum.
  std::vector<float> grey(size_t(t.frames) * P, 0.f);
  float peak = 0;
  for (int f = 0; f < t.frames; ++f)
    for (int c = 0; c < t.channels; ++c)
      for (size_t i = 0; i < P; ++i) {
        float& g = grey[size_t(f) * P + i];
        g += truth.plane(f, c)[i] / float(t.channels);
        if (c == t.channels - 1) peak = std::max(peak, g);
      }
  auto on = [&](int f, size_t i) { return peak > 0 && grey[size_t(f) * P + i] > kObjectBright * peak; };
  MotionQuality q;
  double moving = 0, zero = 0, still = 0, object = 0, zero_object = 0;
  for (int f = 1; f < t.frames; ++f)
    for (size_t i = 0; i < P; ++i) {
      if (!on(f, i)) continue;
      const double tx = tf.plane(f, 0)[i], ty = tf.plane(f, 1)[i], ex = est.plane(f, 0)[i], ey = est.plane(f, 1)[i];
      const double err = std::hypot(ex - tx, ey - ty), size = std::hypot(tx, ty);
      object += err, zero_object += size;
      if (size >= kMovingPx) moving += err, zero += size, ++q.moving_px;
      else still += std::hypot(ex, ey), ++q.still_px;
    }
  const long n = q.moving_px + q.still_px;
  if (n > 0) q.epe_object = object / double(n), q.zero_object = zero_object / double(n);
  if (q.moving_px > 0) q.epe_moving = moving / double(q.moving_px), q.zero_moving = zero / double(q.moving_px);
  if (q.still_px > 0) q.epe_still = still / double(q.still_px);
  // Tracks from frame 0: points whose 3 x 3 neighbourhood is on the object there, at pixel
  // centres, followed by each field (a reference field is a canonical one whose object
  // coordinates are frame 0's: inr/motion_field.hpp).
  if (t.frames >= 3) {
    std::vector<float> start;
    for (int y = 1; y + 1 < t.height; y += 3)
      for (int x = 1; x + 1 < t.width; x += 3) {
        bool inside = true;
        for (int dy = -1; dy <= 1 && inside; ++dy)
          for (int dx = -1; dx <= 1 && inside; ++dx) inside = on(0, size_t(y + dy) * t.width + size_t(x + dx));
        if (inside) start.push_back(float(x) + 0.5f), start.push_back(float(y) + 0.5f);
      }
    q.tracks = long(start.size() / 2);
    auto accel = [&](const Video& field) {
      const std::vector<std::vector<float>> pos = track_points(field, 0, start);
      double sum = 0;
      long count = 0;
      for (int f = 1; f + 1 < t.frames; ++f)
        for (size_t k = 0; k < start.size() / 2; ++k) {
          const double ax = pos[size_t(f) + 1][2 * k] - 2.0 * pos[size_t(f)][2 * k] + pos[size_t(f) - 1][2 * k];
          const double ay = pos[size_t(f) + 1][2 * k + 1] - 2.0 * pos[size_t(f)][2 * k + 1] + pos[size_t(f) - 1][2 * k + 1];
          sum += std::hypot(ax, ay), ++count;
        }
      return count > 0 ? sum / double(count) : 0.0;
    };
    if (q.tracks > 0) q.accel = accel(est), q.accel_true = accel(tf);
  }
  return q;
}

}  // namespace stinr::quality
