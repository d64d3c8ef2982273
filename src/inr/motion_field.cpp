#include "inr/motion_field.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/threads.hpp"

namespace stinr {

void sample_displacement(const float* dx, const float* dy, int height, int width, float x, float y, float& ox,
                         float& oy) {
  // Pixel centres sit at integer + 0.5.
  const float fx = std::clamp(x - 0.5f, 0.f, float(width - 1)), fy = std::clamp(y - 0.5f, 0.f, float(height - 1));
  const int x0 = std::min(int(fx), width - 1), y0 = std::min(int(fy), height - 1);
  const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
  const float ax = fx - float(x0), ay = fy - float(y0);
  auto lerp2 = [&](const float* p) {
    const float top = p[size_t(y0) * width + x0] * (1 - ax) + p[size_t(y0) * width + x1] * ax;
    const float bot = p[size_t(y1) * width + x0] * (1 - ax) + p[size_t(y1) * width + x1] * ax;
    return top * (1 - ay) + bot * ay;
  };
  ox = lerp2(dx), oy = lerp2(dy);
}

namespace {
// Newton on g(q) = q + d(q) - c from (x, y), with the Jacobian I + grad d from central
// differences of the bilinear field (half a pixel), the step capped at 4 pixels; where the
// Jacobian is singular, a fixed-point step q <- c - d(q).
void newton(const float* dx, const float* dy, int height, int width, float cx, float cy, double x, double y, int iterations,
            float& qx, float& qy) {
  auto g = [&](double a, double b, double& gx, double& gy) {
    float ux, uy;
    sample_displacement(dx, dy, height, width, float(a), float(b), ux, uy);
    gx = a + ux - cx, gy = b + uy - cy;
  };
  const double h = 0.5;
  for (int i = 0; i < iterations; ++i) {
    double gx, gy, ax, ay, bx, by, c1, c2, d1, d2;
    g(x, y, gx, gy);
    if (std::fabs(gx) + std::fabs(gy) < 1e-5) break;
    g(x + h, y, ax, ay), g(x - h, y, bx, by), g(x, y + h, c1, c2), g(x, y - h, d1, d2);
    const double j11 = (ax - bx) / (2 * h), j21 = (ay - by) / (2 * h), j12 = (c1 - d1) / (2 * h), j22 = (c2 - d2) / (2 * h);
    const double det = j11 * j22 - j12 * j21;
    double sx = gx, sy = gy;  // the fixed-point step
    if (std::fabs(det) > 1e-6) sx = (j22 * gx - j12 * gy) / det, sy = (-j21 * gx + j11 * gy) / det;
    const double n = std::hypot(sx, sy);
    if (n > 4) sx *= 4 / n, sy *= 4 / n;
    x -= sx, y -= sy;
  }
  qx = float(x), qy = float(y);
}
}  // namespace

void invert_displacement(const float* dx, const float* dy, int height, int width, float cx, float cy, float& qx,
                         float& qy, int iterations) {
  float ux, uy;
  sample_displacement(dx, dy, height, width, cx, cy, ux, uy);
  newton(dx, dy, height, width, cx, cy, cx - ux, cy - uy, iterations, qx, qy);
}

FieldInverse::FieldInverse(const float* dx, const float* dy, int height, int width) : dx_(dx), dy_(dy), h_(height), w_(width) {
  // About 32 points along the longer side, every pixel when the frame is smaller.
  const int step = std::max(1, std::max(height, width) / 32);
  for (int y = step / 2; y < height; y += step)
    for (int x = step / 2; x < width; x += step) {
      const float px = float(x) + 0.5f, py = float(y) + 0.5f;
      float ux, uy;
      sample_displacement(dx, dy, height, width, px, py, ux, uy);
      gx_.push_back(px), gy_.push_back(py), mx_.push_back(px + ux), my_.push_back(py + uy);
    }
}

void FieldInverse::solve(float cx, float cy, float prefer_x, float prefer_y, float& qx, float& qy) const {
  size_t near = 0;
  float best = 1e30f;
  for (size_t k = 0; k < gx_.size(); ++k) {
    const float d = (mx_[k] - cx) * (mx_[k] - cx) + (my_[k] - cy) * (my_[k] - cy);
    if (d < best) best = d, near = k;
  }
  auto residual = [&](float x, float y) {
    float ux, uy;
    sample_displacement(dx_, dy_, h_, w_, x, y, ux, uy);
    return std::hypot(x + ux - cx, y + uy - cy);
  };
  float ux, uy;
  sample_displacement(dx_, dy_, h_, w_, cx, cy, ux, uy);
  const float starts[3][2] = {{cx - ux, cy - uy}, {prefer_x, prefer_y}, {gx_.empty() ? cx : gx_[near], gy_.empty() ? cy : gy_[near]}};
  float bx = 0, by = 0, br = 1e30f, bd = 1e30f;
  bool solved = false;
  for (const auto& st : starts) {
    float x, y;
    newton(dx_, dy_, h_, w_, cx, cy, st[0], st[1], 30, x, y);
    const float r = residual(x, y), d = std::hypot(x - prefer_x, y - prefer_y);
    const bool ok = r < kSolvedPx;
    if ((ok && (!solved || d < bd)) || (!solved && !ok && r < br)) bx = x, by = y, br = r, bd = d, solved = solved || ok;
  }
  qx = bx, qy = by;
}

namespace {
void check_field(const Video& v, int ref, const char* what) {
  if (v.shape.channels != 2) bad_input(std::string(what) + ": a motion field has 2 channels (dx, dy), got " + std::to_string(v.shape.channels));
  if (ref < 0 || ref >= v.shape.frames) bad_input(std::string(what) + ": reference frame " + std::to_string(ref) + " outside the field's " + std::to_string(v.shape.frames) + " frames");
}
}  // namespace

Video reference_field(const Video& canonical, int ref) {
  check_field(canonical, ref, "reference_field");
  const Shape& s = canonical.shape;
  Video out(s);
  const float *rx = canonical.plane(ref, 0), *ry = canonical.plane(ref, 1);
  const FieldInverse inverse(rx, ry, s.height, s.width);
  // Frames on the thread pool: each pixel's solution is its own, so the bits do not depend on it.
  parallel_for(size_t(s.frames), [&](size_t b, size_t e) {
    for (int f = int(b); f < int(e); ++f) {
      if (f == ref) continue;  // zero by definition
      const float *fx = canonical.plane(f, 0), *fy = canonical.plane(f, 1);
      float *ox = out.plane(f, 0), *oy = out.plane(f, 1);
      for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
          const size_t i = size_t(y) * s.width + x;
          const float px = float(x) + 0.5f, py = float(y) + 0.5f;
          float qx, qy;
          inverse.solve(px + fx[i], py + fy[i], px, py, qx, qy);
          ox[i] = qx - px, oy[i] = qy - py;
        }
    }
  });
  return out;
}

std::vector<std::vector<float>> track_points(const Video& canonical, int ref, const std::vector<float>& xy) {
  check_field(canonical, ref, "track_points");
  const Shape& s = canonical.shape;
  std::vector<float> c(xy.size());  // the points' object coordinates
  for (size_t k = 0; k + 1 < xy.size(); k += 2) {
    float ux, uy;
    sample_displacement(canonical.plane(ref, 0), canonical.plane(ref, 1), s.height, s.width, xy[k], xy[k + 1], ux, uy);
    c[k] = xy[k] + ux, c[k + 1] = xy[k + 1] + uy;
  }
  std::vector<std::vector<float>> out(size_t(s.frames), std::vector<float>(xy.size()));
  out[size_t(ref)] = xy;
  // Outwards from the reference frame, each frame's solution preferring the point's position in
  // the frame before it (motion is continuous in time).
  for (int dir : {1, -1})
    for (int f = ref + dir; f >= 0 && f < s.frames; f += dir) {
      const FieldInverse inverse(canonical.plane(f, 0), canonical.plane(f, 1), s.height, s.width);
      const std::vector<float>& prev = out[size_t(f - dir)];
      for (size_t k = 0; k + 1 < xy.size(); k += 2) inverse.solve(c[k], c[k + 1], prev[k], prev[k + 1], out[size_t(f)][k], out[size_t(f)][k + 1]);
    }
  return out;
}

EndpointError endpoint_error(const Video& estimate, const Video& truth, const std::vector<bool>& mask) {
  const Shape& a = estimate.shape;
  const Shape& b = truth.shape;
  if (a.channels != 2 || b.channels != 2 || a.frames != b.frames || a.height != b.height || a.width != b.width)
    bad_input("endpoint error: the motion fields differ in shape (" + a.str() + " against " + b.str() + ")");
  if (mask.size() != size_t(a.frames) * a.plane()) bad_input("endpoint error: the mask does not cover the fields");
  EndpointError e;
  double sum = 0;
  for (int f = 0; f < a.frames; ++f)
    for (size_t i = 0; i < a.plane(); ++i) {
      if (!mask[size_t(f) * a.plane() + i]) continue;
      const double ex = double(estimate.plane(f, 0)[i]) - truth.plane(f, 0)[i];
      const double ey = double(estimate.plane(f, 1)[i]) - truth.plane(f, 1)[i];
      sum += std::sqrt(ex * ex + ey * ey);
      ++e.pixels;
    }
  e.mean_px = e.pixels > 0 ? sum / double(e.pixels) : 0;
  return e;
}

ObjectMotionError object_motion_error(const Video& estimate, const Video& truth_field, const Video& truth_frames) {
  const Shape& t = truth_frames.shape;
  const Shape& m = truth_field.shape;
  if (t.frames != m.frames || t.height != m.height || t.width != m.width)
    bad_input("motion error: the true motion (" + m.str() + ") does not match the true frames (" + t.str() + ")");
  std::vector<float> grey(size_t(t.frames) * t.plane(), 0.f);
  float peak = 0;
  for (int f = 0; f < t.frames; ++f)
    for (int c = 0; c < t.channels; ++c)
      for (size_t i = 0; i < t.plane(); ++i) {
        float& g = grey[size_t(f) * t.plane() + i];
        g += truth_frames.plane(f, c)[i] / float(t.channels);
        if (c == t.channels - 1) peak = std::max(peak, g);
      }
  std::vector<bool> mask(grey.size());
  for (size_t i = t.plane(); i < grey.size(); ++i) mask[i] = peak > 0 && grey[i] > kObjectBright * peak;
  ObjectMotionError e;
  e.estimate = endpoint_error(estimate, truth_field, mask);
  e.zero_px = endpoint_error(Video(truth_field.shape), truth_field, mask).mean_px;
  return e;
}

}  // namespace stinr
