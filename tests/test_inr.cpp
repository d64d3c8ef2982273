// The space-time INR end to end: its gradient (forward model, output activation, Object MLP,
// encoding, warp, Motion MLP) against finite differences of its loss, on both backends; the
// same seed gives the same bits; and training lowers the loss.
#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "backend/counting_backend.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"
#include "inr/inr.hpp"
#include "sim/builtin.hpp"

using namespace stinr;

namespace {

struct Problem {
  Video psf, meas;
};

Problem small_problem(int h, int w, int frames) {
  Problem p;
  p.psf = test::random_psf(h, w, 11);
  p.meas = Video(Shape{frames, 1, h, w});
  Rng rng(12);
  for (auto& v : p.meas.data) v = rng.uniform(0.f, 1.f);
  return p;
}

// The INR at random parameters (seeded): its analytic gradient over `frames` against central
// differences in double of every `stride`-th parameter. Leaves the random parameters set.
struct GradientCheck {
  double err = 0, mx = 0;
  int checked = 0, motion_checked = 0;
};
GradientCheck check_gradient(Inr& inr, uint64_t seed, const std::vector<int>& frames, size_t stride) {
  std::vector<float> p = inr.parameter_values();
  Rng rng(seed);
  for (auto& v : p) v = rng.uniform(-0.5f, 0.5f);
  inr.set_parameter_values(p);
  inr.gradient(frames);
  const std::vector<float> g = inr.gradient_values();
  GradientCheck r;
  for (size_t i = 0; i < p.size(); i += stride) {
    const double h = 1e-3;
    std::vector<float> q = p;
    q[i] = float(p[i] + h);
    inr.set_parameter_values(q);
    const double lp = inr.batch_loss(frames);
    q[i] = float(p[i] - h);
    inr.set_parameter_values(q);
    const double lm = inr.batch_loss(frames);
    const double num = (lp - lm) / (double(float(p[i] + h)) - double(float(p[i] - h)));
    r.err = std::max(r.err, std::fabs(num - g[i]));
    r.mx = std::max(r.mx, std::fabs(num));
    ++r.checked;
    if (i < inr.motion_parameters()) ++r.motion_checked;
  }
  inr.set_parameter_values(p);
  return r;
}

InrConfig tiny() {
  InrConfig c = inr_preset("tiny");
  c.motion_width = 8, c.object_width = 12, c.object_depth = 2, c.enc_levels = 3, c.t_levels = 2, c.motion_xy_levels = 1;
  c.iterations = 10;
  c.output_scale = 2.f;
  return c;
}

// The priors' checks: on every backend, a step of 3 frames whole (batched) and in chunks.
template <class F>
void for_each_step_layout(F&& f) {
  for (Backend* be : test::backends())
    for (bool batched : {true, false}) {
      CAPTURE(be->kind_name());
      CAPTURE(batched);
      InrConfig cfg = tiny();
      cfg.frames_per_step = 3, cfg.batched_step = batched;
      f(*be, batched, cfg);
    }
}

// The Motion MLP was checked, and the gradient is within 2% of the largest difference.
void check_matches(const GradientCheck& gc) {
  CHECK(gc.motion_checked > 10);
  CHECK(gc.mx > 0);
  CHECK(gc.err < 2e-2 * gc.mx);
}

}  // namespace

TEST_CASE("INR gradient matches finite differences of its loss on every backend") {
  const Problem pr = small_problem(12, 10, 3);
  for (Backend* be : test::backends())
  for (bool fused : {true, false}) {
    CAPTURE(be->kind_name());
    CAPTURE(fused);
    InrConfig cfg = tiny();
    cfg.fused_mlp = fused;
    Inr inr(*be, pr.psf, pr.meas, cfg);
    // Random parameters everywhere (the Motion MLP's zero last layer would hide its gradient);
    // every 7th parameter, motion and object alike.
    const GradientCheck gc = check_gradient(inr, 5, {2, 0}, 7);
    const double err = gc.err, mx = gc.mx;
    const int checked = gc.checked, motion_checked = gc.motion_checked;
    CHECK(motion_checked > 10);
    CHECK(checked > 40);
    CHECK(mx > 0);
    CHECK(err < 2e-2 * mx);
    MESSAGE(be->kind_name() << std::string(fused ? " fused" : " per layer") << ": INR gradient error " << err / mx << " over "
                            << checked << " parameters");
  }
}

TEST_CASE("INR gradient with the TV and motion priors matches finite differences of its loss") {
  const Problem pr = small_problem(12, 10, 3);
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    InrConfig cfg = tiny();
    cfg.tv = 0.3f, cfg.motion_l2 = 0.05f;
    Inr inr(*be, pr.psf, pr.meas, cfg);
    const GradientCheck gc = check_gradient(inr, 5, {2, 0}, 7);
    check_matches(gc);
    // The priors change the gradient (they are in it, not only in the loss).
    InrConfig plain_cfg = tiny();
    Inr plain(*be, pr.psf, pr.meas, plain_cfg);
    const GradientCheck pc = check_gradient(plain, 5, {2, 0}, 7);
    CHECK(std::fabs(inr.batch_loss({2, 0}) - plain.batch_loss({2, 0})) > 1e-3 * plain.batch_loss({2, 0}));
    MESSAGE(be->kind_name() << ": INR gradient with priors, error " << gc.err / gc.mx << " over " << gc.checked << " parameters ("
                            << pc.err / pc.mx << " without)");
  }
}

TEST_CASE("INR gradient with the motion-TV prior matches finite differences of its loss, whole steps and in chunks") {
  const Problem pr = small_problem(12, 10, 4);
  for_each_step_layout([&](Backend& be, bool batched, InrConfig cfg) {
    cfg.motion_tv = 0.05f, cfg.motion_tv_eps = 0.05f;
    Inr inr(be, pr.psf, pr.meas, cfg);
    const GradientCheck gc = check_gradient(inr, 5, {2, 0, 3}, 9);
    check_matches(gc);
    // The prior is in the loss and the gradient: the Motion MLP's gradient changes with it.
    InrConfig plain_cfg = cfg;
    plain_cfg.motion_tv = 0;
    Inr plain(be, pr.psf, pr.meas, plain_cfg);
    std::vector<float> p(inr.parameters());
    Rng rng(5);  // check_gradient's parameters
    for (auto& v : p) v = rng.uniform(-0.5f, 0.5f);
    plain.set_parameter_values(p);
    plain.gradient({2, 0, 3});
    const std::vector<float> g0 = plain.gradient_values(), g1 = inr.gradient_values();
    double diff = 0;
    for (size_t i = 0; i < inr.motion_parameters(); ++i) diff = std::max(diff, double(std::fabs(g1[i] - g0[i])));
    CHECK(diff > 1e-3 * gc.mx);
    CHECK(inr.batch_loss({2, 0, 3}) > plain.batch_loss({2, 0, 3}));
    MESSAGE(be.kind_name() << (batched ? " batched" : " in chunks") << ": INR gradient with the motion-TV prior, error "
                           << gc.err / gc.mx << " over " << gc.checked << " parameters");
  });
}

TEST_CASE("INR with the motion gate: its gradient matches finite differences, whole steps and in chunks; the gate scales the motion") {
  const Problem pr = small_problem(12, 10, 4);
  for_each_step_layout([&](Backend& be, bool batched, InrConfig cfg) {
    cfg.motion_gate = 2.f, cfg.motion_l2 = 0.05f;  // a gate prior of the data term's size, from step 0
    cfg.gate_delay = 0;
    Inr inr(be, pr.psf, pr.meas, cfg);
    REQUIRE(inr.parameters() - inr.gate_offset() == gate_grid_params(pr.meas.shape, 1).params());  // 3 x 3 vertices, x and y
    const GradientCheck gc = check_gradient(inr, 5, {2, 0, 3}, 9);
    check_matches(gc);
    // The gates' own gradient: one logit moves one pixel's loss by too little for float
    // differences, so along a random direction over all of them (seeded), against g . v.
    std::vector<float> p = inr.parameter_values();
    inr.gradient({2, 0, 3});
    const std::vector<float> g = inr.gradient_values();
    std::vector<float> v(p.size(), 0.f);
    Rng dir(9);
    double gv = 0, gabs = 0;
    for (size_t i = inr.gate_offset(); i < p.size(); ++i) {
      v[i] = dir.uniform(-1.f, 1.f);
      gv += double(g[i]) * v[i], gabs += std::fabs(double(g[i]) * v[i]);
    }
    const double h = 1e-3;
    std::vector<float> q = p;
    for (size_t i = 0; i < p.size(); ++i) q[i] = float(p[i] + h * v[i]);
    inr.set_parameter_values(q);
    const double lp = inr.batch_loss({2, 0, 3});
    for (size_t i = 0; i < p.size(); ++i) q[i] = float(p[i] - h * v[i]);
    inr.set_parameter_values(q);
    const double lm = inr.batch_loss({2, 0, 3});
    inr.set_parameter_values(p);
    const double num = (lp - lm) / (2 * h), err = std::fabs(num - gv);
    CHECK(gabs > 0);
    CHECK(err < 2e-2 * gabs);
    // A closed gate holds its pixel still; an open one passes the Motion MLP's displacement.
    const std::vector<float> xy = {-0.9f, -0.9f, 0.3f, 0.1f};
    const std::vector<float> before = inr.displacement(xy, 1);
    std::vector<float> closed = p;
    for (size_t i = inr.gate_offset(); i < p.size(); ++i) closed[i] = -1e4f;
    inr.set_parameter_values(closed);
    const std::vector<float> after = inr.displacement(xy, 1);
    for (size_t i = 0; i < xy.size(); ++i) {
      CHECK(std::fabs(before[i]) > 1e-3f);
      CHECK(std::fabs(after[i]) < 1e-6f * std::fabs(before[i]) + 1e-9f);
    }
    MESSAGE(be.kind_name() << (batched ? " batched" : " in chunks") << ": INR gradient with the motion gate, error "
                           << gc.err / gc.mx << " over " << gc.checked << " parameters, the gates' " << err / gabs << " along a direction");
  });
  // The gate and the motion-TV prior are refused together, before any work.
  InrConfig both = tiny();
  both.motion_gate = 0.1f, both.motion_tv = 0.1f;
  CHECK_THROWS_AS(Inr(test::cpu(), pr.psf, pr.meas, both), Error);
}

TEST_CASE("INR: the same seed gives the same bits, on every backend") {
  const Problem pr = small_problem(12, 10, 3);
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    std::vector<float> runs[2];
    for (auto& r : runs) {
      Inr inr(*be, pr.psf, pr.meas, tiny());
      while (!inr.done()) inr.step();
      r = inr.parameter_values();
    }
    CHECK(runs[0] == runs[1]);
    InrConfig other = tiny();
    other.seed = 2;
    Inr inr(*be, pr.psf, pr.meas, other);
    CHECK(inr.parameter_values() != runs[0]);
  }
}

TEST_CASE("INR: the fused MLP ops and the per-layer ops give the same bits, on every backend, in fp32 and fp16") {
  const Problem pr = small_problem(12, 10, 3);
  for (Backend* be : test::backends())
  for (bool half : {false, true}) {
    CAPTURE(be->kind_name());
    CAPTURE(half);
    std::vector<float> params[2], frames[2];
    for (int k = 0; k < 2; ++k) {
      InrConfig cfg = tiny();
      cfg.fused_mlp = k == 0;
      cfg.half_storage = half;
      Inr inr(*be, pr.psf, pr.meas, cfg);
      while (!inr.done()) inr.step();
      params[k] = inr.parameter_values();
      frames[k] = inr.render().data;
    }
    CHECK(params[0] == params[1]);
    CHECK(frames[0] == frames[1]);
  }
}

TEST_CASE("INR: averaged parameters render, and the average stays between the iterates") {
  const Problem pr = small_problem(12, 10, 3);
  InrConfig cfg = tiny();
  Inr plain(test::cpu(), pr.psf, pr.meas, cfg);
  cfg.ema = 0.9f;
  Inr averaged(test::cpu(), pr.psf, pr.meas, cfg);
  while (!plain.done()) plain.step(), averaged.step();
  // Training is unchanged by the average; only what is rendered differs.
  CHECK(plain.parameter_values() == averaged.parameter_values());
  const Video a = plain.render(), b = averaged.render();
  CHECK(a.data != b.data);
  for (float v : b.data) REQUIRE(std::isfinite(v));
  cfg.ema = 1.f;
  CHECK_THROWS_AS(Inr(test::cpu(), pr.psf, pr.meas, cfg), Error);
}

TEST_CASE("INR training lowers the loss") {
  const Problem pr = small_problem(16, 16, 4);
  InrConfig c = tiny();
  c.iterations = 60;
  Inr inr(test::cpu(), pr.psf, pr.meas, c);
  inr.step();
  const double first = inr.loss();
  while (!inr.done()) inr.step();
  CHECK(inr.loss() < 0.7 * first);
}

TEST_CASE("INR without a Motion MLP (a static scene): its gradient, no displacement, one object for every frame") {
  const Problem pr = small_problem(12, 10, 3);
  for (Backend* be : test::backends())
  for (bool fused : {true, false}) {
    CAPTURE(be->kind_name());
    CAPTURE(fused);
    InrConfig cfg = tiny();
    cfg.motion = false;
    cfg.fused_mlp = fused;
    Inr inr(*be, pr.psf, pr.meas, cfg);
    CHECK(inr.motion_parameters() == 0);
    const GradientCheck gc = check_gradient(inr, 6, {1, 2}, 5);
    const double err = gc.err, mx = gc.mx;
    CHECK(mx > 0);
    CHECK(err < 2e-2 * mx);
    // Every frame is the same object, and nothing moves.
    const Video r = inr.render();
    for (int f = 1; f < 3; ++f)
      for (size_t i = 0; i < r.shape.plane(); ++i) CHECK(r.plane(f, 0)[i] == r.plane(0, 0)[i]);
    const std::vector<float> d = inr.displacement({0.1f, -0.2f, 0.5f, 0.5f}, 1);
    for (float v : d) CHECK(v == 0.f);
    // It trains from its own initialisation.
    Inr fresh(*be, pr.psf, pr.meas, cfg);
    fresh.step();
    const double first = fresh.loss();
    for (int k = 0; k < 9; ++k) fresh.step();
    CHECK(fresh.loss() < first);
  }
}

TEST_CASE("INR with measurement weights (saturated pixels out of the loss): gradient, and what is left out has no effect") {
  const Problem pr = small_problem(12, 10, 3);
  Video w(pr.meas.shape, 1.f);
  Rng rng(21);
  for (float& v : w.data) v = rng.uniform() < 0.3f ? 0.f : 1.f;
  // The left-out values changed arbitrarily: the same loss and gradient, bit for bit.
  Video meas2 = pr.meas;
  for (size_t i = 0; i < w.data.size(); ++i)
    if (w.data[i] == 0.f) meas2.data[i] = 50.f;
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    Inr inr(*be, pr.psf, pr.meas, tiny(), w);
    const GradientCheck gc = check_gradient(inr, 5, {2, 0}, 7);
    CHECK(gc.mx > 0);
    CHECK(gc.err < 2e-2 * gc.mx);
    inr.gradient({0, 1});
    const std::vector<float> g = inr.gradient_values();
    const double l = inr.batch_loss({0, 1});
    Inr other(*be, pr.psf, meas2, tiny(), w);
    other.set_parameter_values(inr.parameter_values());
    other.gradient({0, 1});
    CHECK(other.gradient_values() == g);
    CHECK(other.batch_loss({0, 1}) == l);
    // Without the weights the changed values do count.
    Inr plain(*be, pr.psf, meas2, tiny());
    plain.set_parameter_values(inr.parameter_values());
    CHECK(plain.batch_loss({0, 1}) > 10 * l);
  }
  CHECK_THROWS_AS(Inr(test::cpu(), pr.psf, pr.meas, tiny(), Video(Shape{2, 1, 12, 10}, 1.f)), Error);
}

TEST_CASE("INR at the extremes: 8x8 frames, one frame, the encoding's top frequency at 2^15") {
  for (auto [h, w, frames, levels] : {std::tuple{8, 8, 3, 3}, std::tuple{12, 10, 1, 3}, std::tuple{12, 10, 3, 16}}) {
    CAPTURE(h);
    CAPTURE(frames);
    CAPTURE(levels);
    const Problem pr = small_problem(h, w, frames);
    InrConfig cfg = tiny();
    cfg.enc_levels = levels;  // 2^(levels - 1) cycles across the image at the top
    cfg.iterations = 20;
    cfg.frames_per_step = 1;
    Inr inr(test::cpu(), pr.psf, pr.meas, cfg);
    inr.step();
    const double first = inr.loss();
    while (!inr.done()) inr.step();
    const double last = inr.loss();
    CHECK(std::isfinite(first));
    CHECK(std::isfinite(last));
    CHECK(last < first);
    for (float v : inr.render().data) REQUIRE(std::isfinite(v));
    for (float v : inr.parameter_values()) REQUIRE(std::isfinite(v));
  }
}

// The hash grids (the fast preset's encoding) in every place they go: the Object MLP's input at
// x' (the gradient then reaches the Motion MLP through the grid's coordinate gradient), at the
// fixed grid of a static scene, and the Motion MLP's input at (x, y, t). Hashed levels too (a
// table of 2^5 entries). The tables' gradients come from the fixed-point accumulator.
TEST_CASE("INR with hash grids: the gradient of tables and MLPs matches finite differences, on every backend") {
  const Problem pr = small_problem(12, 10, 3);
  struct Variant {
    const char* name;
    bool motion;
    int object_finest, motion_finest, log2_size;
  };
  for (const Variant& v : {Variant{"object grid", true, 8, 0, 12}, Variant{"static, hashed", false, 12, 0, 5},
                           Variant{"object and motion grids", true, 6, 4, 12}})
    for (Backend* be : test::backends()) {
      const std::string name = v.name;
      CAPTURE(name);
      CAPTURE(be->kind_name());
      InrConfig cfg = tiny();
      cfg.motion = v.motion;
      cfg.object_grid = grid_to(v.object_finest);
      cfg.object_grid.log2_size = v.log2_size;
      if (v.motion_finest > 0) cfg.motion_grid = grid_to(v.motion_finest);
      Inr inr(*be, pr.psf, pr.meas, cfg);
      REQUIRE(inr.grid_offset() < inr.parameters());
      const GradientCheck gc = check_gradient(inr, 9, {2, 0}, 5);
      CHECK(gc.mx > 0);
      CHECK(gc.err < 2e-2 * gc.mx);
      MESSAGE(name << " on " << be->kind_name() << ": gradient error " << gc.err / gc.mx << " over " << gc.checked
                     << " parameters");
      // The tables themselves: every one of their parameters against the difference quotient.
      const std::vector<float> p = inr.parameter_values();
      inr.gradient({2, 0});
      const std::vector<float> g = inr.gradient_values();
      double err = 0, mx = 0;
      int nonzero = 0;
      for (size_t i = inr.grid_offset(); i < p.size(); i += 3) {
        std::vector<float> q = p;
        const double h = 1e-3;
        q[i] = float(p[i] + h);
        inr.set_parameter_values(q);
        const double lp = inr.batch_loss({2, 0});
        q[i] = float(p[i] - h);
        inr.set_parameter_values(q);
        const double lm = inr.batch_loss({2, 0});
        const double num = (lp - lm) / (double(float(p[i] + h)) - double(float(p[i] - h)));
        err = std::max(err, std::fabs(num - g[i]));
        mx = std::max(mx, std::fabs(num));
        nonzero += g[i] != 0.f;
      }
      inr.set_parameter_values(p);
      CHECK(nonzero > 10);
      CHECK(err < 2e-2 * mx);
      // Training from the preset's initialisation lowers the loss, and the same seed gives the
      // same bits (the accumulator's order does not matter).
      std::vector<float> runs[2];
      for (auto& r : runs) {
        Inr fresh(*be, pr.psf, pr.meas, cfg);
        fresh.step();
        const double first = fresh.loss();
        while (!fresh.done()) fresh.step();
        CHECK(fresh.loss() < first);
        r = fresh.parameter_values();
      }
      CHECK(runs[0] == runs[1]);
    }
}

TEST_CASE("Hash grid: the fast preset's grid reaches its finest level, and bad grids are refused before any work") {
  for (int finest : {1, 4, 5, 16, 32, 64, 100, 512}) {
    CAPTURE(finest);
    const GridConfig g = grid_to(finest);
    CHECK(g.finest() == finest);
    CHECK(g.levels >= 1);
    CHECK(g.growth <= 1.5f * 1.0001f);
  }
  CHECK(inr_preset("fast").object_grid.on());
  CHECK(!inr_preset("paper").object_grid.on());
  const Problem pr = small_problem(12, 10, 3);
  InrConfig cfg = tiny();
  cfg.object_grid = grid_to(8);
  cfg.object_grid.log2_size = 30;  // beyond 32-bit indices
  CHECK_THROWS_AS(Inr(test::cpu(), pr.psf, pr.meas, cfg), Error);
}

// A step's frames through the MLPs and the forward model at once (B x N points, one batched
// FFT) against frame by frame: the same bits, parameters and frames, for the fused and the
// per-layer MLP kernels, with grids, for a static scene, and with a batch that does not fill B.
TEST_CASE("INR: the batched step gives the same bits as the step frame by frame, on every backend") {
  const Problem pr = small_problem(12, 10, 5);
  struct Variant {
    const char* name;
    bool fused, motion, grids;
    int frames_per_step;
    bool half = false;
    float motion_tv = 0, motion_gate = 0;
  };
  for (const Variant& v : {Variant{"fused", true, true, false, 2}, Variant{"per layer", false, true, false, 3},
                           Variant{"grids", true, true, true, 2}, Variant{"static", true, false, false, 4},
                           Variant{"fp16 fused", true, true, false, 2, true}, Variant{"fp16 per layer", false, true, false, 3, true},
                           Variant{"motion tv", true, true, false, 3, false, 0.05f}, Variant{"motion tv per layer", false, true, false, 2, false, 0.05f},
                           Variant{"motion gate", true, true, false, 3, false, 0, 0.05f}, Variant{"motion gate per layer", false, true, true, 2, false, 0, 0.05f}})
    for (Backend* be : test::backends()) {
      const std::string name = v.name;
      CAPTURE(name);
      CAPTURE(be->kind_name());
      std::vector<float> params[2], frames[2];
      for (int k = 0; k < 2; ++k) {
        InrConfig cfg = tiny();
        cfg.fused_mlp = v.fused, cfg.motion = v.motion, cfg.frames_per_step = v.frames_per_step;
        if (v.grids) cfg.object_grid = grid_to(8), cfg.motion_grid = grid_to(4);
        cfg.batched_step = k == 0;
        cfg.half_storage = v.half;
        cfg.motion_tv = v.motion_tv, cfg.motion_gate = v.motion_gate;
        Inr inr(*be, pr.psf, pr.meas, cfg);
        while (!inr.done()) inr.step();
        inr.gradient({4, 1, 3});  // three frames: a batch of B and one left, or one of 3 (or 4)
        params[k] = inr.gradient_values();
        const std::vector<float> p = inr.parameter_values();
        params[k].insert(params[k].end(), p.begin(), p.end());
        frames[k] = inr.render().data;
      }
      CHECK(params[0] == params[1]);
      CHECK(frames[0] == frames[1]);
    }
}

TEST_CASE("INR in fp16 storage: near fp32, its gradient the straight-through one, odd widths refused") {
  const Problem pr = small_problem(12, 10, 3);
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    std::vector<float> params[2], frames[2];
    for (int k = 0; k < 2; ++k) {
      InrConfig cfg = tiny();
      cfg.half_storage = k == 1;
      Inr inr(*be, pr.psf, pr.meas, cfg);
      while (!inr.done()) inr.step();
      params[k] = inr.parameter_values();
      frames[k] = inr.render().data;
      for (float v : frames[k]) REQUIRE(std::isfinite(v));
    }
    // Different bits (halves were stored), close values: 10 steps apart by rounding only.
    CHECK(params[0] != params[1]);
    double d = 0, m = 0;
    for (size_t i = 0; i < frames[0].size(); ++i) {
      d = std::max(d, std::fabs(double(frames[0][i]) - frames[1][i]));
      m = std::max(m, std::fabs(double(frames[0][i])));
    }
    MESSAGE(be->kind_name() << ": fp16 frames within " << d / m << " of fp32 (max norm)");
    CHECK(d < 2e-2 * m);
    // The gradient: the fp32 parameters' gradient through the half copy (each half weight's
    // derivative passed straight to its fp32 parameter). Finite differences see the loss of
    // rounded weights, a staircase of half ULPs (2^-11 relative) under the step h = 1e-3: a
    // looser tolerance than fp32's.
    for (bool fused : {true, false}) {
      CAPTURE(fused);
      InrConfig cfg = tiny();
      cfg.half_storage = true, cfg.fused_mlp = fused;
      Inr inr(*be, pr.psf, pr.meas, cfg);
      const GradientCheck gc = check_gradient(inr, 5, {2, 0}, 7);
      MESSAGE(be->kind_name() << std::string(fused ? " fused" : " per layer") << ": fp16 INR gradient error " << gc.err / gc.mx << " over "
                              << gc.checked << " parameters");
      CHECK(gc.mx > 0);
      CHECK(gc.err < 5e-2 * gc.mx);
    }
    InrConfig odd = tiny();
    odd.half_storage = true, odd.object_width = 13;
    CHECK_THROWS_WITH_AS(Inr(*be, pr.psf, pr.meas, odd), doctest::Contains("needs even widths"), Error);
  }
}

TEST_CASE("memory: the INR's estimate is what its parts allocate, counted on a backend that runs nothing") {
  auto counting = make_counting_backend();
  {
    BufferPtr a = counting->alloc(10), b = counting->alloc(20);
    a.reset();
    CHECK(counting->live_floats() == 20);
    CHECK(counting->peak_floats() == 30);
  }
  CHECK(counting->live_floats() == 0);

  // Building only the frames a step holds and adding the rest of the measurements gives what
  // the whole video's model counts.
  InrConfig cfg = inr_preset("tiny");
  cfg.motion = true;
  cfg.frames_per_step = 2;
  const Shape s{5, 3, 24, 20};
  Video psf, meas;
  psf.shape = {1, 3, 24, 20};
  psf.data.assign(psf.shape.count(), 0.f);
  meas.shape = s;
  meas.data.assign(s.count(), 0.f);
  CHECK(inr_memory_bytes(s, cfg) == inr_counted_floats(psf, meas, cfg) * sizeof(float));
  // Frames beyond a step's add their measurements only; a batched step holds more than frame by frame.
  const Shape longer{25, 3, 24, 20};
  CHECK(inr_memory_bytes(longer, cfg) - inr_memory_bytes(s, cfg) == 20 * s.channels * s.plane() * sizeof(float));
  InrConfig one = cfg;
  one.batched_step = false;
  CHECK(inr_memory_bytes(s, one) < inr_memory_bytes(s, cfg));
}
