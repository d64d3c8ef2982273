#include "check/gradient_check.hpp"
#include "check/selftest.hpp"

#include <cstdio>
#include <map>

#include "backend/select.hpp"
#include "check/adjoint_check.hpp"
#include "check/kernel_check.hpp"
#include "core/format.hpp"
#include "core/rng.hpp"
#include "recon/diffuser_model.hpp"
#include "recon/tv_gradient.hpp"
#include "recon/weighted_operator.hpp"

namespace stinr {
namespace {

std::string sci(double v) { return num(v, 3); }

// A random non-negative PSF with one channel plane per channel (seeded).
Video random_psf(int c, int h, int w, uint64_t seed) {
  Video p(Shape{1, c, h, w});
  Rng rng(seed);
  for (auto& v : p.data) v = rng.uniform();
  return p;
}

struct OpCase {
  int frames, channels, h, w;
};

// One self-test: each section runs its checks, says a line for each and records it; failures
// are counted as they come.
class Selftest {
 public:
  Selftest(Backend& test, Backend& ref, const SelftestOptions& opt) : test_(test), ref_(ref), opt_(opt) {
    ops_ = {{1, 1, 1, 1}, {2, 1, 75, 100}, {1, 3, 48, 64}};
    if (opt.large) ops_.push_back({1, 1, 768, 1024});
    backends_ = {&test};
    if (test.kind() != BackendKind::Cpu) backends_.push_back(&ref);
  }

  SelftestReport run() {
    // Kernel parity: only meaningful when the backend under test is not cpu_ref itself.
    if (test_.kind() != BackendKind::Cpu) kernel_parity();
    if (wanted("diffuser")) diffuser();
    if (wanted("weighted")) weighted();
    if (wanted("tv_gradient") || wanted("fgp")) tv_gradient();
    if (wanted("encode") || wanted("mlp") || wanted("inr_output") || wanted("gradient")) gradients();
    return finish();
  }

 private:
  void say(const std::string& s) const {
    if (opt_.progress) opt_.progress(s);
  }
  bool wanted(const std::string& name) const { return opt_.filter.empty() || name.find(opt_.filter) != std::string::npos; }

  // One line per check, and a failure entry when it fails.
  void report(bool pass, const std::string& what, const std::string& detail) {
    say(std::string(pass ? "  ok    " : "  FAIL  ") + what + ": " + detail);
    if (!pass) {
      rep_.failures++;
      failures_.push(what);
    }
  }

  // Each kernel's cases against the reference backend, one record per kernel.
  void kernel_parity() {
    struct Agg {
      Parity parity;
      uint64_t max_ulp = 0;
      double max_rel = 0, bound = 0;
      bool pass = true;
      int cases = 0;
      std::string reason;
    };
    std::map<std::string, Agg> agg;
    std::vector<std::string> order;
    for (const KernelCase& c : kernel_cases()) {
      if (!wanted(c.name)) continue;
      const KernelResult r = check_kernel(c, test_, ref_, opt_.seed);
      say(std::string(r.pass ? "  ok    " : "  FAIL  ") + c.name + " [" + c.variant + "] max_ulp " +
          std::to_string(r.max_ulp) + " max_rel_err " + sci(r.max_rel_err) + (r.pass ? "" : ": " + r.message));
      if (!agg.count(c.name)) order.push_back(c.name);
      Agg& a = agg.try_emplace(c.name, Agg{r.parity}).first->second;
      if (r.parity != c.parity) a.reason = kDeviceArithmetic;  // exact on the reference devices only
      else if (c.parity == Parity::Bounded) a.reason = c.bound_reason;
      a.max_ulp = std::max(a.max_ulp, r.max_ulp);
      a.max_rel = std::max(a.max_rel, r.max_rel_err);
      a.bound = r.bound;
      a.pass = a.pass && r.pass;
      a.cases++;
      if (!r.pass) failures_.push(r.message);
    }
    for (const auto& name : order) {
      const Agg& a = agg[name];
      Json k = Json::object();
      k.set("name", name).set("parity", a.parity == Parity::Exact ? "exact" : "bounded");
      k.set("max_ulp", double(a.max_ulp)).set("max_rel_err", a.max_rel).set("bound", a.bound);
      k.set("pass", a.pass).set("cases", a.cases);
      if (!a.reason.empty()) k.set("bound_reason", a.reason);
      kernels_.push(k);
      if (!a.pass) rep_.failures++;
    }
  }

  // One operator's adjoint test, recorded and reported.
  void check_adjoint(LinearOperator& op) {
    const AdjointResult r = adjoint_check(op, opt_.seed);
    Json a = Json::object();
    a.set("operator", r.op).set("backend", r.backend).set("shape", r.variant);
    a.set("error", r.error).set("tolerance", r.tolerance).set("pass", r.pass);
    adjoint_.push(a);
    report(r.pass, "adjoint " + r.op + " " + r.variant + " on " + r.backend, "error " + sci(r.error));
  }

  // The forward model at tiny, awkward, colour and realistic sizes: its adjoint on each
  // backend, its parity between them.
  void diffuser() {
    for (const OpCase& oc : ops_) {
      const Video psf = random_psf(oc.channels, oc.h, oc.w, opt_.seed + 7);
      for (Backend* be : backends_) {
        DiffuserModel op(*be, psf, oc.frames);
        check_adjoint(op);
      }
      if (test_.kind() == BackendKind::Cpu) continue;
      const ParityResult p = operator_parity(
          [&](Backend& b) { return std::unique_ptr<LinearOperator>(new DiffuserModel(b, psf, oc.frames)); }, test_, ref_,
          opt_.seed, 2e-5);
      Json o = Json::object();
      o.set("operator", p.op).set("backend", p.backend).set("shape", p.variant);
      o.set("max_rel_err", p.max_rel_err).set("bound", p.bound).set("pass", p.pass);
      operators_.push(o);
      report(p.pass, "parity " + p.op + " " + p.variant, "max_rel_err " + sci(p.max_rel_err));
    }
  }

  // The weighted forward model (saturated pixels out of the loss): its adjoint with random 0/1
  // weights.
  void weighted() {
    for (const OpCase& oc : ops_) {
      const Video psf = random_psf(oc.channels, oc.h, oc.w, opt_.seed + 11);
      for (Backend* be : backends_) {
        DiffuserModel A(*be, psf, oc.frames);
        Rng rng(opt_.seed + 13);
        std::vector<float> w(A.range().count());
        for (float& v : w) v = rng.uniform() < 0.8f ? 1.f : 0.f;
        WeightedOperator op(A, w);
        check_adjoint(op);
      }
    }
  }

  // The finite differences of (space-time) TV against the divergence FGP's primal half takes:
  // one frame, frames of one and three channels, a temporal weight of 0 (the 2-D TV), 0.5 and 3;
  // pixels of their own (only the temporal term, which is zero at mu_t 0: no operator to check).
  void tv_gradient() {
    for (const OpCase& oc : {OpCase{3, 1, 1, 1}, OpCase{1, 1, 9, 7}, OpCase{5, 1, 12, 10}, OpCase{4, 3, 8, 11}})
      for (float mu : {0.f, 0.5f, 3.f})
        for (Backend* be : backends_) {
          if (oc.h == 1 && oc.w == 1 && mu == 0) continue;
          TvGradient op(*be, Shape{oc.frames, oc.channels, oc.h, oc.w}, mu);
          check_adjoint(op);
        }
  }

  // Backward kernels against finite differences, on every backend.
  void gradients() {
    for (Backend* be : backends_)
      for (const GradientResult& r : gradient_checks(*be, opt_.seed)) {
        Json g = Json::object();
        g.set("op", r.op).set("backend", r.backend).set("shape", r.variant);
        g.set("error", r.error).set("tolerance", r.tolerance).set("pass", r.pass);
        gradients_.push(g);
        report(r.pass, "gradient " + r.op + " " + r.variant + " on " + r.backend, "error " + sci(r.error));
      }
  }

  SelftestReport finish() {
    const long verr = validation_errors(test_);
    if (verr > 0) {
      rep_.failures++;
      failures_.push(std::to_string(verr) + " Vulkan validation errors");
    }
    rep_.pass = rep_.failures == 0;
    rep_.json = Json::object();
    rep_.json.set("backend", test_.kind_name()).set("device", test_.device_name()).set("seed", double(opt_.seed));
    rep_.json.set("kernels", kernels_).set("adjoint", adjoint_).set("operators", operators_);
    // Whether division and sqrt are held to bit-exactness here (kernel_check.hpp's reference_arithmetic).
    rep_.json.set("reference_arithmetic", reference_arithmetic(test_.kind(), test_.device_name()));
    rep_.json.set("gradients", gradients_);
    rep_.json.set("validation_errors", double(verr)).set("failures", failures_).set("pass", rep_.pass);
    return rep_;
  }

  Backend &test_, &ref_;
  const SelftestOptions& opt_;
  std::vector<OpCase> ops_;
  std::vector<Backend*> backends_;
  SelftestReport rep_;
  Json kernels_ = Json::array(), adjoint_ = Json::array(), operators_ = Json::array(), failures_ = Json::array();
  Json gradients_ = Json::array();
};

}  // namespace

SelftestReport run_selftest(Backend& test, Backend& ref, const SelftestOptions& opt) { return Selftest(test, ref, opt).run(); }

}  // namespace stinr
