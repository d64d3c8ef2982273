// The INR's output range and its divergence guard on scenes that used to break them: a bright
// textured object drifting across the field keeps its texture (the ceiling follows the
// brightest frame, and widens when a fit reaches it), and batches of well- and badly-fitted
// frames are not taken for divergence. CPU backend, short schedules; the library API.
#include <algorithm>
#include <cmath>

#include "helpers.hpp"
#include "inr/inr.hpp"
#include "pipeline/inr_run.hpp"
#include "pipeline/reconstruct.hpp"
#include "sim/optics.hpp"
#include "sim/procedural.hpp"
#include "sim/simulate.hpp"

using namespace stinr;

namespace {

struct Case {
  Simulation sim;
  ProceduralScene scene;
};

Case drifting(int H, int W, int F, double photons, uint64_t seed) {
  Case c;
  c.scene = procedural_scene({"translate", F, 1, H, W, seed});
  SensorModel sensor;
  sensor.photons = photons;
  c.sim = simulate(test::cpu(), c.scene.frames, microlens_psf(H, W, 1, seed), sensor, seed + 1);
  return c;
}

// Correlation of the truth and the reconstruction over the object's pixels (truth > 0.3): a
// textured object keeps it near 1, a flat clipped blob loses it.
double texture_correlation(const Video& truth, const Video& rec) {
  double st = 0, sr = 0, stt = 0, srr = 0, str = 0;
  long n = 0;
  for (size_t i = 0; i < truth.data.size(); ++i) {
    if (truth.data[i] < 0.3f) continue;
    const double t = truth.data[i], r = rec.data[i];
    st += t, sr += r, stt += t * t, srr += r * r, str += t * r, ++n;
  }
  const double ct = stt - st * st / double(n), cr = srr - sr * sr / double(n), c = str - st * sr / double(n);
  return n > 10 && ct > 0 && cr > 0 ? c / std::sqrt(ct * cr) : 0;
}

// reconstruct() options for the INR with its Motion MLP and a short schedule.
pipeline::Options motion_inr(int iters, int warm_start) {
  pipeline::Options o;
  o.method = "inr";
  o.inr.motion = true;
  o.inr.iters = iters, o.inr.warm_start = warm_start;
  o.history = false;
  return o;
}

}  // namespace

TEST_CASE("the output ceiling: from the brightest frame, never the mean of the frames") {
  // Frames of a bright 3x3 block walking across a dark field: the mean of the frames dims it by
  // the number of frames; the per-frame estimate does not, and a lone spike does not count.
  Video v(Shape{8, 1, 16, 16});
  for (int f = 0; f < 8; ++f) {
    for (int y = 7; y <= 9; ++y)
      for (int x = 2 * f - 1; x <= 2 * f + 1; ++x) v.at(f, 0, y, std::max(x, 0)) = 4.f;
    v.at(f, 0, 3, 3) = 40.f;  // a noise spike
  }
  CHECK(output_scale_from(v) == doctest::Approx(1.5f * 4.f));
  for (int f = 0; f < 8; ++f) v.at(f, 0, 3, 3) = 0.f;  // 69 values at 4: 6 in frame 0 (clipped at the edge), 9 in each other
  CHECK(at_ceiling(v, 4.f) == doctest::Approx(69.0 / double(v.data.size())));
  CHECK(at_ceiling(v, 4.f / kCeilingLevel) == doctest::Approx(69.0 / double(v.data.size())));
  CHECK(at_ceiling(v, 4.01f / kCeilingLevel) == 0);
  CHECK(at_ceiling(v, 100.f) == 0);
  CHECK(at_ceiling(Video(), 1.f) == 0);
}

TEST_CASE("INR: a bright textured object drifting across the field keeps its texture, below the ceiling") {
  Backend& be = test::cpu();
  const Case c = drifting(48, 64, 8, 50, 5);
  const pipeline::Options o = motion_inr(500, 300);
  const pipeline::Result r = pipeline::reconstruct(be, c.sim.psf, c.sim.sensor.counts, o);
  REQUIRE(r.inr);
  const double corr = texture_correlation(c.sim.truth, r.frames);
  pipeline::Options f;
  f.method = "fista", f.history = false, f.fista.tv = 1e-3f;
  const double fista = texture_correlation(c.sim.truth, pipeline::reconstruct(be, c.sim.psf, c.sim.sensor.counts, f).frames);
  MESSAGE("drifting object: " << 100 * r.inr->ceiling_fraction << "% of values at the ceiling " << r.inr->config.output_scale
                              << ", texture correlation on the object " << corr << " (FISTA-TV frame by frame: " << fista << ")");
  CHECK(r.inr->ceiling_fraction <= kCeilingFraction);
  CHECK(corr > 0.8 * fista);
}

TEST_CASE("INR: a ceiling set too low is widened until the fit stays below it, and says so") {
  Backend& be = test::cpu();
  const Case c = drifting(40, 48, 6, 50, 7);
  Video meas = c.sim.sensor.counts;
  const float ymax = max_value(meas);
  for (float& v : meas.data) v /= ymax;
  pipeline::InrOptions io;
  io.preset = "small", io.motion = true, io.iters = 300, io.warm_start = 200;
  pipeline::InrSpec run = pipeline::inr_spec(be, c.sim.psf, meas, io, nullptr, Video());
  const float top = output_scale_from(run.warm_start) / 1.5f;  // the frames' 99.9th percentile
  for (float& v : run.warm_start.data) v = std::min(v, 0.2f * top);  // the ceiling estimate comes from these: far too low
  std::vector<std::string> notes;
  pipeline::Observer obs;
  obs.message = [&](const std::string& m) { notes.push_back(m); };
  const pipeline::InrResult r = pipeline::run_inr(be, c.sim.psf, meas, run, {}, obs);
  bool widened = false;
  for (const std::string& n : notes) widened = widened || n.find("widening it to") != std::string::npos;
  MESSAGE("ceiling widened to " << r.config.output_scale << ", values at it " << r.ceiling_fraction);
  CHECK(widened);
  CHECK(r.ceiling_fraction <= kCeilingFraction);
  CHECK(r.config.output_scale >= doctest::Approx(kWidening * output_scale_from(run.warm_start)));
}

TEST_CASE("INR: batches of well- and badly-fitted frames are not divergence") {
  // A fast drift over 25 frames: early in the warm start the last frames are fitted far worse
  // than the first, and a batch of them reads more than 10x the best batch's loss. The guard
  // compares losses relative to each batch's energy and only above the zero image's.
  Backend& be = test::cpu();
  const Case c = drifting(40, 56, 25, 50, 1005);
  const pipeline::Options o = motion_inr(100, 500);
  pipeline::Result r;
  CHECK_NOTHROW(r = pipeline::reconstruct(be, c.sim.psf, c.sim.sensor.counts, o));
  CHECK(r.rollbacks == 0);
}
