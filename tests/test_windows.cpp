// The INR's windows over a long video (pipeline/windows.hpp): where they lie, the blend of their
// overlaps, the motion and tracks chained through them, and shards joined with the bits of one
// run over every window.
#include <cmath>

#include "helpers.hpp"
#include "core/error.hpp"
#include "core/settings.hpp"
#include "pipeline/reconstruct.hpp"
#include "pipeline/windows.hpp"
#include "backend/select.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"

using namespace stinr;
using namespace stinr::pipeline;

TEST_CASE("window_spans: overlapping windows cover the video, the last one shorter; overlap past half a window refused") {
  auto starts = [](const std::vector<WindowSpan>& s) {
    std::vector<int> v;
    for (const auto& w : s) v.push_back(w.f0 * 100 + w.n);
    return v;
  };
  CHECK(starts(window_spans(24, 8, 2)) == std::vector<int>{8, 608, 1208, 1806});
  CHECK(starts(window_spans(24, 8, 0)) == std::vector<int>{8, 808, 1608});
  CHECK(starts(window_spans(25, 8, 0)) == std::vector<int>{8, 808, 1608, 2401});
  CHECK(starts(window_spans(9, 25, 5)) == std::vector<int>{9});  // one window: no overlap to check
  CHECK(starts(window_spans(9, 0, 0)) == std::vector<int>{9});
  CHECK(starts(window_spans(60, 25, 5)) == std::vector<int>{25, 2025, 4020});
  CHECK_THROWS_AS(window_spans(24, 8, 5), SettingError);
  CHECK_THROWS_AS(window_spans(24, 8, -1), SettingError);
  // Every frame in one or two windows.
  for (int F : {26, 60, 61, 100})
    for (int K : {0, 1, 5, 12}) {
      std::vector<int> count(size_t(F), 0);
      for (const auto& w : window_spans(F, 25, K))
        for (int f = w.f0; f < w.f0 + w.n; ++f) ++count[size_t(f)];
      for (int c : count) CHECK((c == 1 || c == 2));
    }
}

TEST_CASE("shard_windows: contiguous blocks, every window once; more shards than windows refused by name") {
  std::vector<int> seen(7, 0);
  int next = 0;
  for (int k = 0; k < 3; ++k) {
    const WindowRange r = shard_windows(7, k, 3);
    CHECK(r.first == next);
    CHECK(r.end > r.first);
    for (int w = r.first; w < r.end; ++w) ++seen[size_t(w)];
    next = r.end;
  }
  CHECK(next == 7);
  for (int s : seen) CHECK(s == 1);
  CHECK_THROWS_WITH_AS(shard_windows(3, 0, 4), doctest::Contains("at most 3 shards"), SettingError);
  CHECK_THROWS_AS(shard_windows(3, 3, 3), SettingError);
  CHECK_THROWS_AS(shard_windows(3, -1, 3), SettingError);
}

namespace {

// Windows over a scene translating by v pixels a frame in x: each window's canonical field
// d_f(p) = c_k - v f (its own object coordinates, offset by c_k), frames of value k + 1.
std::vector<WindowOutput> rigid_windows(const std::vector<WindowSpan>& spans, int H, int W, float v) {
  std::vector<WindowOutput> parts;
  for (size_t k = 0; k < spans.size(); ++k) {
    WindowOutput p;
    p.index = int(k), p.f0 = spans[k].f0;
    p.rec = Video(Shape{spans[k].n, 1, H, W});
    for (float& x : p.rec.data) x = float(k + 1);
    p.motion = Video(Shape{spans[k].n, 2, H, W});
    for (int f = 0; f < spans[k].n; ++f)
      for (size_t i = 0; i < p.rec.shape.plane(); ++i) p.motion.plane(f, 0)[i] = 3.f * float(k) - v * float(spans[k].f0 + f);
    p.frame_residual.assign(size_t(spans[k].n), double(k + 1));
    parts.push_back(std::move(p));
  }
  return parts;
}

}  // namespace

TEST_CASE("blend_windows: overlaps blend with weights that sum to one and rise smoothly; the rest is each window's own") {
  const auto spans = window_spans(24, 8, 3);
  const Shape video{24, 1, 16, 16};
  const auto parts = rigid_windows(spans, 16, 16, 0.f);
  const Video v = blend_windows(spans, parts, video);
  float prev = 0;
  for (int f = 0; f < 24; ++f) {
    const float x = v.plane(f, 0)[0];
    CHECK(x >= prev);  // windows of value 1 to 5: the blend never goes back
    prev = x;
  }
  CHECK(v.plane(0, 0)[0] == 1.f);
  CHECK(v.plane(4, 0)[0] == 1.f);                      // window 0's own (window 1 starts at 5)
  CHECK(v.plane(8, 0)[0] == 2.f);                      // window 1's own
  CHECK(v.plane(23, 0)[0] == 5.f);  // windows at 0, 5, 10, 15, 20
  for (int j = 0; j < 3; ++j) {
    const float w = blend_weight(j, 3);
    CHECK(w > 0.f);
    CHECK(w < 1.f);
    CHECK(v.plane(5 + j, 0)[0] == doctest::Approx(1.f + w).epsilon(1e-6));
    CHECK(blend_weight(j, 3) + blend_weight(2 - j, 3) == doctest::Approx(1.f).epsilon(1e-6));  // symmetric
  }
  // The residual: each frame's windows weighted as their frames are.
  double expect = 0;
  for (int f = 0; f < 24; ++f) expect += v.plane(f, 0)[0];
  CHECK(blended_residual(spans, parts) == doctest::Approx(expect).epsilon(1e-6));
  // A window missing, or of another shape, is refused by name.
  auto missing = parts;
  missing.erase(missing.begin() + 1);
  CHECK_THROWS_WITH_AS(blend_windows(spans, missing, video), doctest::Contains("windows: 4 of the video's 5"), Error);
  auto shifted = parts;
  shifted[2].f0 = 11;
  CHECK_THROWS_WITH_AS(blend_windows(spans, shifted, video), doctest::Contains("window 2 (frames 10-17)"), Error);
}

TEST_CASE("reference_to_first and stitched_tracks: a translation is followed through overlapping windows to frame 0") {
  const int H = 20, W = 24;
  const float v = 0.5f;
  const auto spans = window_spans(30, 8, 2);  // windows at 0, 6, 12, 18, 24
  const auto parts = rigid_windows(spans, H, W, v);
  const Shape video{30, 1, H, W};
  const Video d = reference_to_first(spans, parts, video);
  const Video rec = blend_windows(spans, parts, video);
  const Trajectories t = stitched_tracks(spans, parts, rec);
  for (int f = 0; f < 30; ++f) {
    // Pixel p of frame f shows what frame 0 shows at p - v f, in every window.
    CHECK(d.plane(f, 0)[size_t(H / 2) * W + W / 2] == doctest::Approx(-v * f).epsilon(1e-4));
    CHECK(std::fabs(d.plane(f, 1)[size_t(H / 2) * W + W / 2]) < 1e-4);
    CHECK(t.positions[size_t(f)][0] == doctest::Approx(t.start[0] + v * f).epsilon(1e-4));
  }
  CHECK(t.owner[5] == 0);
  CHECK(t.owner[6] == 1);  // the later window's from its first frame
  CHECK(t.owner[29] == 4);
  // Without overlap the previous window's last frame stands in for the next one's first: no
  // motion across a seam, so each seam loses one frame's motion (documented).
  const auto apart = window_spans(30, 10, 0);
  const Video d0 = reference_to_first(apart, rigid_windows(apart, H, W, v), video);
  CHECK(d0.plane(29, 0)[size_t(H / 2) * W + W / 2] == doctest::Approx(-v * (29 - 2)).epsilon(1e-4));
}

TEST_CASE("shards: a video's windows fitted in three shards and joined give the bits of one run over every window") {
  Backend& be = test::cpu();
  const int N = 32, F = 14;
  SensorModel sensor;
  sensor.photons = 20;
  const Simulation sim = simulate(be, render_scene("hydra", F, 1, N, N, 1), microlens_psf(N, N, 1, 1, MicrolensMask{}), sensor, 3);
  Options o;
  o.method = "inr";
  o.inr.preset = "tiny", o.inr.iters = 60, o.inr.window = 5, o.inr.overlap = 2, o.inr.warm_start = 20;
  o.history = true;
  const Result whole = reconstruct(be, sim.psf, sim.sensor.counts, o);
  REQUIRE(whole.batches == 4);  // windows at 0, 3, 6, 9
  std::vector<InrResult> shards;
  float ymax = 0;
  double zero = 0;
  for (int k = 0; k < 3; ++k) {
    o.shard = {k, 3};
    Result r = reconstruct(be, sim.psf, sim.sensor.counts, o);
    CHECK(r.frames.data.empty());
    ymax = r.measurement_max, zero = r.zero_residual;
    shards.push_back(std::move(*r.inr));
  }
  auto shards_missing = shards;
  shards_missing.erase(shards_missing.begin() + 1);
  CHECK_THROWS_AS(join_shards(shards_missing, sim.sensor.counts.shape, ymax, zero), Error);
  const Result joined = join_shards(std::move(shards), sim.sensor.counts.shape, ymax, zero);
  CHECK(joined.frames.data == whole.frames.data);
  CHECK(joined.motion.data == whole.motion.data);
  CHECK(joined.residual == whole.residual);
  CHECK(joined.inr->steps == whole.inr->steps);
  const Trajectories a = trajectories(*joined.inr), b = trajectories(*whole.inr);
  CHECK(a.positions == b.positions);
  CHECK(a.on_object == b.on_object);
  CHECK(joined.loss.size() == whole.loss.size());
  // Given the video's summary, each shard reads only its own frames, with the same bits.
  o.shard = {};
  const VideoSummary summary = summarize(sim.sensor.counts, o);
  CHECK(summary.window == 5);
  CHECK(summary.overlap == 2);
  std::vector<InrResult> parts;
  for (int k = 0; k < 3; ++k) {
    Options p = o;
    p.shard = {k, 3}, p.summary = &summary;
    const WindowRange fr = shard_frames(summary, k, 3);
    Result r = reconstruct(be, sim.psf, sim.sensor.counts.frames(fr.first, fr.end - fr.first), p);
    parts.push_back(std::move(*r.inr));
    // Not as many frames as the shard's windows cover: refused.
    if (k == 1) CHECK_THROWS_AS(reconstruct(be, sim.psf, sim.sensor.counts.frames(0, fr.end - fr.first + 1), p), SettingError);
  }
  const Result from_summary = join_shards(std::move(parts), sim.sensor.counts.shape, summary.ymax, summary.zero_residual);
  CHECK(from_summary.frames.data == whole.frames.data);
  CHECK(from_summary.motion.data == whole.motion.data);
  CHECK(from_summary.residual == whole.residual);
  // A shard of a baseline, and more shards than windows, are refused before any work.
  Options f = o;
  f.method = "fista", f.shard = {0, 2};
  CHECK_THROWS_WITH_AS(reconstruct(be, sim.psf, sim.sensor.counts, f), doctest::Contains("only the INR is sharded"), SettingError);
  o.shard = {0, 6};
  CHECK_THROWS_WITH_AS(reconstruct(be, sim.psf, sim.sensor.counts, o), doctest::Contains("at most 4 shards"), SettingError);
}

TEST_CASE("slurm_gpu_index: a Slurm task takes its own GPU where the node shows every GPU, auto's choice where it shows its own") {
  auto dev = [](int i, const char* type, const char* why = "") {
    DeviceInfo d;
    d.index = i, d.type = type, d.rejected_because = why, d.name = "gpu" + std::to_string(i);
    return d;
  };
  const std::vector<DeviceInfo> four = {dev(0, "discrete"), dev(1, "discrete"), dev(2, "discrete"), dev(3, "discrete"),
                                        dev(4, "cpu")};
  CHECK(slurm_gpu_index(four, "2") == 2);
  CHECK(slurm_gpu_index(four, "3,1") == 3);
  CHECK(slurm_gpu_index(four, "0") == 0);
  // The task sees only its own GPU (cgroup constraint): auto's usual pick.
  CHECK(slurm_gpu_index({dev(0, "discrete"), dev(1, "cpu")}, "2") == -1);
  // Not indices, past the GPUs, or none listed.
  CHECK(slurm_gpu_index(four, "gpu:2") == -1);
  CHECK(slurm_gpu_index(four, "7") == -1);
  CHECK(slurm_gpu_index(four, "") == -1);
  CHECK(slurm_gpu_index(four, "1,,2") == -1);
  // Slurm counts every GPU of the node: a device stinr cannot use keeps its place, and is not taken.
  const std::vector<DeviceInfo> gap = {dev(0, "discrete", "too old"), dev(1, "discrete"), dev(2, "discrete"), dev(3, "cpu")};
  CHECK(slurm_gpu_index(gap, "1") == 1);
  CHECK(slurm_gpu_index(gap, "0") == -1);
}
