#include "pipeline/windows.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/settings.hpp"
#include "core/threads.hpp"
#include "inr/motion_field.hpp"

namespace stinr::pipeline {
namespace {

constexpr double kHalfPi = 1.5707963267948966;

// The window frame f belongs to: the latest starting at or before it.
int owner_of(const std::vector<WindowSpan>& spans, int f) {
  int k = 0;
  while (k + 1 < int(spans.size()) && spans[size_t(k) + 1].f0 <= f) ++k;
  return k;
}

// The frame where window k (k >= 1) is tied to the one before: its own first frame when they
// overlap, else the earlier window's last.
int link_frame(const std::vector<WindowSpan>& spans, int k) {
  const WindowSpan& prev = spans[size_t(k) - 1];
  return std::min(spans[size_t(k)].f0, prev.f0 + prev.n - 1);
}

// A window's canonical field, zeros when it has none.
Video canonical(const WindowOutput& w) {
  if (!w.motion.data.empty()) return w.motion;
  return Video(Shape{w.rec.shape.frames, 2, w.rec.shape.height, w.rec.shape.width});
}

}  // namespace

std::vector<WindowSpan> window_spans(int frames, int window, int overlap) {
  if (frames < 1) bad_input("window_spans: no frames");
  const int W = window > 0 ? std::min(window, frames) : frames;
  if (W == frames) return {WindowSpan{0, frames}};
  // At most half a window, so that no frame lies in three windows.
  if (overlap < 0 || overlap > W / 2)
    bad_setting("overlap", std::to_string(overlap), "must be in [0, " + std::to_string(W / 2) + "] (half a window) for windows of " +
                                                        std::to_string(W) + " frames");
  const int stride = W - overlap;
  std::vector<WindowSpan> spans;
  for (int f0 = 0;; f0 += stride) {
    spans.push_back({f0, std::min(W, frames - f0)});
    if (f0 + W >= frames) break;
  }
  return spans;
}

WindowRange shard_windows(int windows, int index, int count) {
  const std::string given = std::to_string(index) + "/" + std::to_string(count);
  if (count < 1 || index < 0 || index >= count)
    bad_setting("shard", given, "expected K/N with 0 <= K < N (K counts from 0, as Slurm's array task ids do)");
  if (count > windows)
    bad_setting("shard", given, "the video has " + std::to_string(windows) + " window(s): at most " + std::to_string(windows) +
                                    " shards (a shard is a block of whole windows)");
  return {int(long(index) * windows / count), int(long(index + 1) * windows / count)};
}

float blend_weight(int j, int k) {
  const double s = std::sin(kHalfPi * double(j + 1) / double(k + 1));
  return float(s * s);
}

void check_windows(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts, const Shape& video) {
  if (parts.size() != spans.size())
    bad_input("the windows: " + std::to_string(parts.size()) + " of the video's " + std::to_string(spans.size()));
  for (size_t k = 0; k < spans.size(); ++k) {
    const WindowOutput& p = parts[k];
    const Shape& r = p.rec.shape;
    const std::string which = "window " + std::to_string(k) + " (frames " + std::to_string(spans[k].f0) + "-" +
                              std::to_string(spans[k].f0 + spans[k].n - 1) + ")";
    if (p.index != int(k) || p.f0 != spans[k].f0) bad_input(which + ": missing, or out of order");
    if (r.frames != spans[k].n || r.channels != video.channels || r.height != video.height || r.width != video.width)
      bad_input(which + ": its frames are " + r.str() + ", not " + std::to_string(spans[k].n) + " of the video's");
    if (!p.motion.data.empty() && !(p.motion.shape == Shape{spans[k].n, 2, video.height, video.width}))
      bad_input(which + ": its motion is " + p.motion.shape.str());
    if (p.frame_residual.size() != size_t(spans[k].n)) bad_input(which + ": its residuals are not one per frame");
  }
}

Video blend_windows(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts, const Shape& video) {
  check_windows(spans, parts, video);
  Video out(video);
  const size_t frame = size_t(video.channels) * video.plane();
  for (size_t k = 0; k < spans.size(); ++k) {
    const int f0 = spans[k].f0, n = spans[k].n;
    // This window's frames before the next window starts are its own; the overlap is blended.
    const int next = k + 1 < spans.size() ? spans[k + 1].f0 : f0 + n;
    const int overlap = f0 + n - next;
    for (int f = f0; f < f0 + n; ++f) {
      const float* a = parts[k].rec.plane(f - f0, 0);
      float* o = out.plane(f, 0);
      if (f < next) {
        // Frames an earlier window already wrote (this window's overlap with it) are blended there.
        if (k > 0 && f < spans[k - 1].f0 + spans[k - 1].n) continue;
        std::copy(a, a + frame, o);
        continue;
      }
      const float w = blend_weight(f - next, overlap);
      const float* b = parts[k + 1].rec.plane(f - next, 0);
      for (size_t i = 0; i < frame; ++i) o[i] = a[i] * (1.f - w) + b[i] * w;
    }
  }
  return out;
}

double blended_residual(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts) {
  double sum = 0;
  for (size_t k = 0; k < spans.size(); ++k) {
    const int f0 = spans[k].f0, n = spans[k].n;
    const int next = k + 1 < spans.size() ? spans[k + 1].f0 : f0 + n;
    const int prev_end = k > 0 ? spans[k - 1].f0 + spans[k - 1].n : f0;
    for (int f = f0; f < f0 + n; ++f) {
      if (f < prev_end) continue;  // counted with the earlier window
      const double r = parts[k].frame_residual[size_t(f - f0)];
      if (f < next) {
        sum += r;
        continue;
      }
      const double w = blend_weight(f - next, f0 + n - next);
      sum += r * (1 - w) + parts[k + 1].frame_residual[size_t(f - next)] * w;
    }
  }
  return sum;
}

Video owner_motion(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts, const Shape& video) {
  Video out(Shape{video.frames, 2, video.height, video.width});
  for (int f = 0; f < video.frames; ++f) {
    const int k = owner_of(spans, f);
    const WindowOutput& p = parts[size_t(k)];
    if (p.motion.data.empty()) continue;
    const float* src = p.motion.plane(f - spans[size_t(k)].f0, 0);
    std::copy(src, src + 2 * video.plane(), out.plane(f, 0));
  }
  return out;
}

Video reference_to_first(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts, const Shape& video) {
  const int H = video.height, W = video.width;
  Video out(Shape{video.frames, 2, H, W});
  // link: the reference field to frame 0 at the current window's first frame.
  Video link(Shape{1, 2, H, W});
  for (size_t k = 0; k < spans.size(); ++k) {
    const Video local = reference_field(canonical(parts[k]), 0);  // to the window's first frame
    const int f0 = spans[k].f0, n = spans[k].n;
    // The frames this window gives (those it owns, and the next window's link frame).
    const int last = k + 1 < spans.size() ? link_frame(spans, int(k) + 1) : f0 + n - 1;
    const int owned_end = k + 1 < spans.size() ? spans[k + 1].f0 : f0 + n;
    Video next_link(Shape{1, 2, H, W});
    // The window's frames on the thread pool (each pixel on its own: the same bits).
    const int count = std::max(last, owned_end - 1) - f0 + 1;
    parallel_for(size_t(count), [&](size_t b, size_t e) {
      for (int f = f0 + int(b); f < f0 + int(e); ++f) {
        const float *lx = local.plane(f - f0, 0), *ly = local.plane(f - f0, 1);
        const bool owned = f < owned_end, linking = k + 1 < spans.size() && f == last;
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x) {
            const size_t i = size_t(y) * W + x;
            // Where this pixel's point is in the window's first frame, then in frame 0.
            const float px = float(x) + 0.5f + lx[i], py = float(y) + 0.5f + ly[i];
            float gx, gy;
            sample_displacement(link.plane(0, 0), link.plane(0, 1), H, W, px, py, gx, gy);
            const float dx = lx[i] + gx, dy = ly[i] + gy;
            if (owned) out.plane(f, 0)[i] = dx, out.plane(f, 1)[i] = dy;
            if (linking) next_link.plane(0, 0)[i] = dx, next_link.plane(0, 1)[i] = dy;
          }
      }
    });
    link = std::move(next_link);
  }
  return out;
}

Trajectories stitched_tracks(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts, const Video& rec) {
  const Shape& s = rec.shape;
  Trajectories t;
  const int step = std::max(2, int(std::lround(std::max(s.height, s.width) / 16.0)));
  for (int y = step / 2; y < s.height; y += step)
    for (int x = step / 2; x < s.width; x += step) t.start.push_back(float(x) + 0.5f), t.start.push_back(float(y) + 0.5f);
  const size_t P = t.start.size() / 2;
  // Brightness (mean over channels) of frame 0 against its maximum.
  float peak = 0;
  std::vector<float> grey(s.plane(), 0.f);
  for (int c = 0; c < s.channels; ++c)
    for (size_t i = 0; i < s.plane(); ++i) grey[i] += rec.plane(0, c)[i] / float(s.channels);
  for (float g : grey) peak = std::max(peak, g);
  for (size_t p = 0; p < P; ++p) {
    const size_t i = size_t(t.start[2 * p + 1]) * size_t(s.width) + size_t(t.start[2 * p]);
    t.on_object.push_back(peak > 0 && grey[i] > kOnObject * peak);
  }
  t.positions.resize(size_t(s.frames));
  t.owner.resize(size_t(s.frames));
  std::vector<float> from = t.start;  // the points in the current window's first frame
  for (size_t k = 0; k < spans.size(); ++k) {
    const int f0 = spans[k].f0;
    const auto tracks = track_points(canonical(parts[k]), 0, from);
    const int owned_end = k + 1 < spans.size() ? spans[k + 1].f0 : f0 + spans[k].n;
    for (int f = f0; f < owned_end; ++f) t.positions[size_t(f)] = tracks[size_t(f - f0)], t.owner[size_t(f)] = int(k);
    if (k + 1 < spans.size()) from = tracks[size_t(link_frame(spans, int(k) + 1) - f0)];
  }
  return t;
}

}  // namespace stinr::pipeline
