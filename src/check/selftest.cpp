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

}  // namespace

SelftestReport run_selftest(Backend& test, Backend& ref, const SelftestOptions& opt) {
  SelftestReport rep;
  auto say = [&](const std::string& s) { if (opt.progress) opt.progress(s); };
  auto wanted = [&](const std::string& name) { return opt.filter.empty() || name.find(opt.filter) != std::string::npos; };
  Json kernels = Json::array(), adjoint = Json::array(), operators = Json::array(), failures = Json::array();

  // Kernel parity: only meaningful when the backend under test is not cpu_ref itself.
  if (test.kind() != BackendKind::Cpu) {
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
      const KernelResult r = check_kernel(c, test, ref, opt.seed);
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
      if (!r.pass) failures.push(r.message);
    }
    for (const auto& name : order) {
      const Agg& a = agg[name];
      Json k = Json::object();
      k.set("name", name).set("parity", a.parity == Parity::Exact ? "exact" : "bounded");
      k.set("max_ulp", double(a.max_ulp)).set("max_rel_err", a.max_rel).set("bound", a.bound);
      k.set("pass", a.pass).set("cases", a.cases);
      if (!a.reason.empty()) k.set("bound_reason", a.reason);
      kernels.push(k);
      if (!a.pass) rep.failures++;
    }
  }

  // One line per check, and a failure entry when it fails.
  auto report = [&](bool pass, const std::string& what, const std::string& detail) {
    say(std::string(pass ? "  ok    " : "  FAIL  ") + what + ": " + detail);
    if (!pass) {
      rep.failures++;
      failures.push(what);
    }
  };

  // Operators: the forward model at tiny, awkward, colour and realistic sizes.
  std::vector<OpCase> ops = {{1, 1, 1, 1}, {2, 1, 75, 100}, {1, 3, 48, 64}};
  if (opt.large) ops.push_back({1, 1, 768, 1024});
  std::vector<Backend*> backends = {&test};
  if (test.kind() != BackendKind::Cpu) backends.push_back(&ref);
  // One operator's adjoint test, recorded and reported.
  auto check_adjoint = [&](LinearOperator& op) {
    const AdjointResult r = adjoint_check(op, opt.seed);
    Json a = Json::object();
    a.set("operator", r.op).set("backend", r.backend).set("shape", r.variant);
    a.set("error", r.error).set("tolerance", r.tolerance).set("pass", r.pass);
    adjoint.push(a);
    report(r.pass, "adjoint " + r.op + " " + r.variant + " on " + r.backend, "error " + sci(r.error));
  };
  if (wanted("diffuser")) {
    for (const OpCase& oc : ops) {
      const Video psf = random_psf(oc.channels, oc.h, oc.w, opt.seed + 7);
      for (Backend* be : backends) {
        DiffuserModel op(*be, psf, oc.frames);
        check_adjoint(op);
      }
      if (test.kind() != BackendKind::Cpu) {
        const ParityResult p = operator_parity(
            [&](Backend& b) { return std::unique_ptr<LinearOperator>(new DiffuserModel(b, psf, oc.frames)); }, test, ref,
            opt.seed, 2e-5);
        Json o = Json::object();
        o.set("operator", p.op).set("backend", p.backend).set("shape", p.variant);
        o.set("max_rel_err", p.max_rel_err).set("bound", p.bound).set("pass", p.pass);
        operators.push(o);
        report(p.pass, "parity " + p.op + " " + p.variant, "max_rel_err " + sci(p.max_rel_err));
      }
    }
  }

  // The weighted forward model (saturated pixels out of the loss): its adjoint with random 0/1
  // weights.
  if (wanted("weighted")) {
    for (const OpCase& oc : ops) {
      const Video psf = random_psf(oc.channels, oc.h, oc.w, opt.seed + 11);
      for (Backend* be : backends) {
        DiffuserModel A(*be, psf, oc.frames);
        Rng rng(opt.seed + 13);
        std::vector<float> w(A.range().count());
        for (float& v : w) v = rng.uniform() < 0.8f ? 1.f : 0.f;
        WeightedOperator op(A, w);
        check_adjoint(op);
      }
    }
  }

  // Backward kernels against finite differences, on every backend.
  Json gradients = Json::array();
  if (wanted("encode") || wanted("mlp") || wanted("inr_output") || wanted("gradient"))
    for (Backend* be : backends)
      for (const GradientResult& r : gradient_checks(*be, opt.seed)) {
        Json g = Json::object();
        g.set("op", r.op).set("backend", r.backend).set("shape", r.variant);
        g.set("error", r.error).set("tolerance", r.tolerance).set("pass", r.pass);
        gradients.push(g);
        report(r.pass, "gradient " + r.op + " " + r.variant + " on " + r.backend, "error " + sci(r.error));
      }

  const long verr = validation_errors(test);
  if (verr > 0) {
    rep.failures++;
    failures.push(std::to_string(verr) + " Vulkan validation errors");
  }
  rep.pass = rep.failures == 0;
  rep.json = Json::object();
  rep.json.set("backend", test.kind_name()).set("device", test.device_name()).set("seed", double(opt.seed));
  rep.json.set("kernels", kernels).set("adjoint", adjoint).set("operators", operators);
  // Whether division and sqrt are held to bit-exactness here (kernel_check.hpp's reference_arithmetic).
  rep.json.set("reference_arithmetic", reference_arithmetic(test.kind(), test.device_name()));
  rep.json.set("gradients", gradients);
  rep.json.set("validation_errors", double(verr)).set("failures", failures).set("pass", rep.pass);
  return rep;
}

}  // namespace stinr
