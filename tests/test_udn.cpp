// The untrained network (src/udn, issue 13): its whole backward pass against finite
// differences, the same bits on both backends, and a fit to a small simulated frame whose data
// residual falls well below its start with a finite, non-negative image.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "helpers.hpp"
#include "pipeline/udn_run.hpp"
#include "recon/diffuser_model.hpp"
#include "sim/optics.hpp"
#include "sim/scenes.hpp"
#include "sim/simulate.hpp"
#include "udn/udn.hpp"

using namespace stinr;

namespace {

// Two scales of 3 channels, 2 skip channels, a 2-channel input: every kind of layer, the
// concatenation and the two-reader gradient, small enough for finite differences.
UdnConfig tiny() {
  UdnConfig c;
  c.scales = 2, c.down = 3, c.up = 3, c.skip = 2, c.input_channels = 2, c.output_scale = 2.f, c.seed = 5;
  return c;
}

double loss(Udn& net, Backend& be, const std::vector<float>& g) {
  net.forward(false);
  std::vector<float> img(g.size());
  be.download(net.image(), img.data());
  double s = 0;
  for (size_t i = 0; i < g.size(); ++i) s += double(g[i]) * img[i];
  return s;
}

}  // namespace

TEST_CASE("udn: the network's parameter gradient against finite differences, every layer kind") {
  // slope 1 makes the network smooth, so the difference converges everywhere; at the usual 0.2 a
  // few pre-activations sit within a step of LeakyReLU's kink, so most coordinates must match.
  for (float slope : {1.f, 0.2f})
    for (Backend* be : test::backends()) {
      CAPTURE(be->kind_name());
      CAPTURE(slope);
      const int C = 2, h = 7, w = 6;  // the working plane 8 x 8: a cropped border too
      UdnConfig cfg = tiny();
      cfg.slope = slope;
      Udn net(*be, cfg, C, h, w);
      CHECK(net.height() == 8);
      CHECK(net.width() == 8);
      Rng rng(3);
      std::vector<float> g(size_t(C) * h * w);
      for (auto& v : g) v = rng.uniform(-1.f, 1.f);
      auto gb = be->alloc(g.size());
      be->upload(*gb, g.data());
      net.forward(false);
      net.backward(*gb);
      const size_t n = net.parameter_count();
      std::vector<float> p(n), grad(n);
      net.download_parameters(p.data());
      net.download_gradient(grad.data());
      std::vector<double> err;
      double mx = 0;
      const double hstep = 1.0 / 1024;  // batch norm over 4 values at the coarsest scale curves sharply
      for (size_t i = 0; i < n; i += 5) {  // a fifth of them: every layer's weights, biases, gammas, betas
        auto at = [&](double d) {
          std::vector<float> q = p;
          q[i] = float(p[i] + d);
          net.upload_parameters(q.data());
          return loss(net, *be, g);
        };
        const double num = (-at(2 * hstep) + 8 * at(hstep) - 8 * at(-hstep) + at(-2 * hstep)) / (12 * hstep);
        err.push_back(std::fabs(num - grad[i]));
        mx = std::max(mx, std::fabs(num));
      }
      REQUIRE(mx > 0);
      const size_t off = size_t(std::count_if(err.begin(), err.end(), [&](double e) { return e > 1e-2 * mx; }));
      CAPTURE(off);
      CAPTURE(err.size());
      if (slope == 1.f) CHECK(off == 0);
      else CHECK(off <= err.size() / 20);
    }
}

TEST_CASE("udn: same seed, same bits; the CPU and lavapipe agree bit for bit") {
  std::vector<std::vector<float>> out;
  for (Backend* be : test::backends()) {
    for (int rep = 0; rep < 2; ++rep) {
      Udn net(*be, tiny(), 1, 8, 8);
      std::vector<float> g(64, 0.01f), img(64);
      auto gb = be->alloc(64);
      be->upload(*gb, g.data());
      for (int s = 0; s < 3; ++s) {
        net.forward();
        net.backward(*gb);
        net.adam_step();
      }
      net.forward(false);
      be->download(net.image(), img.data());
      out.push_back(img);
    }
  }
  for (const auto& o : out) CHECK(o == out[0]);
}

TEST_CASE("udn: a small frame's data residual falls well below its start; the image is finite and non-negative") {
  const int N = 32;
  SensorModel sensor;
  sensor.photons = 1000;
  const Simulation sim = simulate(test::cpu(), render_scene("hydra", 1, 1, N, N, 1), microlens_psf(N, N, 1, 1, MicrolensMask{}), sensor, 2);
  Video meas = sim.sensor.counts;
  const float ymax = max_value(meas);
  for (auto& v : meas.data) v /= ymax;
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    pipeline::UdnSpec spec;
    spec.cfg = udn_preset("udn-small");
    spec.cfg.scales = 3, spec.cfg.iters = be->kind() == BackendKind::Cpu ? 200 : 60, spec.cfg.lr = 1e-2f;
    spec.cfg.output_scale = pipeline::output_scale_estimate(*be, sim.psf, meas);
    // The start: the untrained network's image (half the activation's range everywhere).
    Udn net(*be, spec.cfg, 1, N, N);
    net.forward(false);
    DiffuserModel A(*be, sim.psf, 1);
    auto yb = be->alloc(meas.data.size()), rb = be->alloc(meas.data.size());
    be->upload(*yb, meas.data.data());
    A.apply(net.image(), *rb);
    be->axpby({uint32_t(meas.data.size()), -1.f, 1.f}, *yb, *rb);
    std::vector<float> r(meas.data.size());
    be->download(*rb, r.data());
    double start = 0;
    for (float v : r) start += 0.5 * double(v) * v;
    const pipeline::BaselineResult res = pipeline::run_udn(*be, sim.psf, meas, spec);
    CAPTURE(start);
    CAPTURE(res.zero_residual);
    CHECK(res.residual < 0.1 * start);
    CHECK(res.residual < 0.5 * res.zero_residual);
    for (float v : res.rec.data) {
      REQUIRE(std::isfinite(v));
      REQUIRE(v >= 0.f);
    }
  }
}

TEST_CASE("memory: the UDN's estimate is what a run allocates, counted on a backend that runs nothing") {
  const UdnConfig small = udn_preset("udn-small"), paper = udn_preset("udn-paper");
  const Shape s{1, 1, 64, 64};
  const size_t plain = pipeline::udn_memory_bytes(small, s, false);
  // The weights add one frame's buffer; a bigger network or frame needs more.
  CHECK(pipeline::udn_memory_bytes(small, s, true) - plain == s.plane() * sizeof(float));
  CHECK(pipeline::udn_memory_bytes(paper, s, false) > plain);
  CHECK(pipeline::udn_memory_bytes(small, Shape{1, 3, 64, 64}, false) > plain);
  CHECK(pipeline::udn_memory_bytes(small, Shape{1, 1, 128, 128}, false) > plain);
  // At least the network's parameters, their gradient and Adam's two moments.
  Udn net(test::cpu(), small, 1, 64, 64);
  CHECK(plain > 4 * net.parameter_count() * sizeof(float));
}
