#pragma once
// The INR's windows over a long video and what joins them, without I/O: where each window lies
// (consecutive windows share `overlap` frames), the video blended from the windows' own frames,
// the motion to frame 0 of the whole video chained through the windows, and tracks that run
// the whole video. One process (run_inr) and `stinr merge` of shards join windows with these
// same functions, so both give the same bits.
//
// Chaining: each window has its own object coordinates. A window's first frame lies in the
// window before it (in their overlap); where the windows do not overlap, the previous window's
// last frame stands in for it (no motion is assumed across that seam). Frame f belongs to the
// latest window starting at or before it: its motion and tracks come from that window,
// continued from where the earlier windows left its first frame.
#include <vector>

#include "core/video.hpp"

namespace stinr::pipeline {

struct WindowSpan {
  int f0 = 0, n = 0;
};

// Windows of `window` frames (0, or at least `frames`: one window of every frame) starting
// every window - overlap frames; the last one ends at the last frame and may be shorter (it
// still overlaps the one before by `overlap`). overlap in [0, window / 2], so that no frame lies
// in three windows: SettingError otherwise.
std::vector<WindowSpan> window_spans(int frames, int window, int overlap);

// Shard `index` of `count` (0-based) of a video's `windows`: a contiguous block of them, the
// first and one past the last, [index x windows / count, (index + 1) x windows / count).
// SettingError ("shard") when count is above the windows or index is not below count.
struct WindowRange {
  int first = 0, end = 0;
};
WindowRange shard_windows(int windows, int index, int count);

// The weight of the later window at frame j (0-based) of an overlap of k frames: a raised
// cosine from near 0 to near 1, sin^2(pi/2 (j + 1) / (k + 1)); the earlier window has 1 minus it.
float blend_weight(int j, int k);

// What one window's fit leaves: its frames (n x channels x H x W) and the Motion MLP's canonical
// field (n x 2 x H x W; empty without a Motion MLP), the data residual of each of its frames,
// and its steps.
struct WindowOutput {
  int index = 0;  // its place in window_spans
  int f0 = 0;
  Video rec, motion;
  std::vector<double> frame_residual;
  int steps = 0;
};

// The windows of a whole video (every span present, in order): BadInput unless `parts` holds
// exactly the spans' windows, each of its shape.
void check_windows(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts, const Shape& video);

// The video (frames x channels x H x W): each frame from its window, overlaps blended by
// blend_weight. Fixed order per value: earlier * (1 - w) + later * w.
Video blend_windows(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts, const Shape& video);

// The data residual of the video: per frame, its windows' residuals weighted as blend_windows
// weighs their frames (an upper bound of the blended frame's own residual, by convexity; equal
// to it outside the overlaps), summed over frames in order.
double blended_residual(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts);

// Each frame's canonical field from the window it belongs to (frames x 2 x H x W), for the
// divergence check; zeros without motion.
Video owner_motion(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts, const Shape& video);

// The reference field to frame 0 of the whole video (inr/motion_field.hpp), frames x 2 x H x W:
// pixel p of frame f shows what frame 0 shows at p + D_f(p), chained through the windows.
Video reference_to_first(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts, const Shape& video);

// Tracks of material points through the whole video: points on a grid of about 16 per side,
// started in frame 0 and carried into each window from its first frame. on_object marks the
// points where frame 0 is brighter than kOnObject of its maximum; owner: each frame's window.
constexpr float kOnObject = 0.25f;
struct Trajectories {
  std::vector<float> start;                   // (x, y) pixels per point, in frame 0
  std::vector<std::vector<float>> positions;  // per frame: (x, y) per point
  std::vector<bool> on_object;                // per point
  std::vector<int> owner;                     // per frame: the window it belongs to
};
Trajectories stitched_tracks(const std::vector<WindowSpan>& spans, const std::vector<WindowOutput>& parts, const Video& rec);

}  // namespace stinr::pipeline
