#include "inr/motion_field.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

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

void invert_displacement(const float* dx, const float* dy, int height, int width, float cx, float cy, float& qx,
                         float& qy, int iterations) {
  // Newton on g(q) = q + d(q) - c with the Jacobian I + grad d from central differences of the
  // bilinear field (half a pixel), the step capped at 4 pixels; where the Jacobian is singular,
  // a fixed-point step q <- c - d(q).
  auto g = [&](double x, double y, double& gx, double& gy) {
    float ux, uy;
    sample_displacement(dx, dy, height, width, float(x), float(y), ux, uy);
    gx = x + ux - cx, gy = y + uy - cy;
  };
  double x = cx, y = cy;
  {
    float ux, uy;
    sample_displacement(dx, dy, height, width, cx, cy, ux, uy);
    x = cx - ux, y = cy - uy;
  }
  const double h = 0.5;
  for (int i = 0; i < iterations; ++i) {
    double gx, gy, ax, ay, bx, by, cxp, cyp, dxp, dyp;
    g(x, y, gx, gy);
    if (std::fabs(gx) + std::fabs(gy) < 1e-5) break;
    g(x + h, y, ax, ay), g(x - h, y, bx, by), g(x, y + h, cxp, cyp), g(x, y - h, dxp, dyp);
    const double j11 = (ax - bx) / (2 * h), j21 = (ay - by) / (2 * h), j12 = (cxp - dxp) / (2 * h), j22 = (cyp - dyp) / (2 * h);
    const double det = j11 * j22 - j12 * j21;
    double sx, sy;
    if (std::fabs(det) > 1e-6) {
      sx = (j22 * gx - j12 * gy) / det, sy = (-j21 * gx + j11 * gy) / det;
    } else {
      sx = gx, sy = gy;  // the fixed-point step
    }
    const double n = std::hypot(sx, sy);
    if (n > 4) sx *= 4 / n, sy *= 4 / n;
    x -= sx, y -= sy;
  }
  qx = float(x), qy = float(y);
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
  for (int f = 0; f < s.frames; ++f) {
    const float *fx = canonical.plane(f, 0), *fy = canonical.plane(f, 1);
    float *ox = out.plane(f, 0), *oy = out.plane(f, 1);
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const size_t i = size_t(y) * s.width + x;
        if (f == ref) continue;  // zero by definition
        const float px = float(x) + 0.5f, py = float(y) + 0.5f;
        float qx, qy;
        invert_displacement(rx, ry, s.height, s.width, px + fx[i], py + fy[i], qx, qy);
        ox[i] = qx - px, oy[i] = qy - py;
      }
  }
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
  for (int f = 0; f < s.frames; ++f)
    for (size_t k = 0; k + 1 < xy.size(); k += 2) {
      if (f == ref) {
        out[size_t(f)][k] = xy[k], out[size_t(f)][k + 1] = xy[k + 1];
        continue;
      }
      invert_displacement(canonical.plane(f, 0), canonical.plane(f, 1), s.height, s.width, c[k], c[k + 1],
                          out[size_t(f)][k], out[size_t(f)][k + 1]);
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
