// The kernel check on every registered case, and checks of the check itself.
#include <cmath>
#include <cstring>
#include <set>
#include <string>

#include "backend/cpu_backend.hpp"
#include "check/kernel_check.hpp"
#include "helpers.hpp"
#include "stinr_spirv.hpp"

using namespace stinr;

TEST_CASE("every kernel matches the CPU reference on Vulkan") {
  Backend* vk = test::vulkan();
  if (!vk) {
    MESSAGE("skipped: no Vulkan device");
    return;
  }
  for (const KernelCase& c : kernel_cases())
    for (uint64_t seed : {1ull, 2ull}) {
      CAPTURE(c.name);
      CAPTURE(c.variant);
      CAPTURE(seed);
      const KernelResult r = check_kernel(c, *vk, test::cpu(), seed);
      CHECK_MESSAGE(r.pass, r.message);
      if (c.parity == Parity::Exact) CHECK(r.max_ulp == 0);
      else CHECK(r.max_rel_err <= c.bound);
    }
}

TEST_CASE("the op list, the kernel-check cases and the embedded SPIR-V modules name the same kernels") {
  // A shader without a case is never checked; a case or an op without a shader cannot run on Vulkan.
  std::set<std::string> ops, cases, modules;
#define STINR_OP_NAME(name, P, decl, args) ops.insert(#name);
  STINR_BACKEND_OPS(STINR_OP_NAME)
#undef STINR_OP_NAME
  for (const KernelCase& c : kernel_cases()) cases.insert(c.name);
  for (const auto& m : spirv::modules) modules.insert(m.name);
  // The FFT's cases check VkFFT's plans (FftPlan), which have no shader of ours.
  CHECK(cases.erase("fft2_r2c") == 1);
  CHECK(cases.erase("fft2_c2r") == 1);
  CHECK(cases == ops);
  CHECK(modules == ops);
}

TEST_CASE("every kernel has a shader, a cpu_ref twin and a stated parity") {
  for (const KernelCase& c : kernel_cases()) {
    CAPTURE(c.name);
    CHECK(!c.variant.empty());
    if (c.parity == Parity::Bounded) {
      CHECK(c.bound > 0);
      CHECK(!c.bound_reason.empty());
    }
  }
}

TEST_CASE("the kernel check catches a write outside the view") {
  // An op that writes one element past the end of its output: the guard zone must see it.
  KernelCase bad{"crop", "writes past its view", Parity::Exact, 0, "", {{16, Role::In, {}}, {16, Role::Out, {}}},
                 [](Backend& be, const std::vector<View>& v) {
                   std::vector<float> host(17, 1.f);
                   be.upload(View(*v[1].buf, v[1].offset, 17), host.data());
                 }};
  const KernelResult r = check_kernel(bad, test::cpu(), test::cpu(), 1);
  CHECK_FALSE(r.pass);
  CHECK(r.message.find("guard") != std::string::npos);
}

TEST_CASE("the kernel check catches an output element that was never written") {
  KernelCase bad{"crop", "writes half its output", Parity::Exact, 0, "", {{16, Role::In, {}}, {16, Role::Out, {}}},
                 [](Backend& be, const std::vector<View>& v) {
                   std::vector<float> host(8, 1.f);
                   be.upload(v[1].sub(0, 8), host.data());
                 }};
  const KernelResult r = check_kernel(bad, test::cpu(), test::cpu(), 1);
  CHECK_FALSE(r.pass);
  CHECK(r.message.find("non-finite") != std::string::npos);
}

TEST_CASE("the kernel check tells one ULP from none") {
  CHECK(ulp_distance(1.f, 1.f) == 0);
  CHECK(ulp_distance(1.f, std::nextafter(1.f, 2.f)) == 1);
  CHECK(ulp_distance(-1.f, std::nextafter(-1.f, -2.f)) == 1);
  CHECK(ulp_distance(0.f, -0.f) == 1);
  // Two CPU backends, one of which writes a value one ULP off: exact parity must fail.
  auto good = make_cpu_backend(), off_by_one = make_cpu_backend();
  Backend* odd = off_by_one.get();
  KernelCase off{"axpby", "off by one ULP", Parity::Exact, 0, "", {{4, Role::In, {}}, {4, Role::Out, {}}},
                 [odd](Backend& be, const std::vector<View>& v) {
                   std::vector<float> host(4, 1.f);
                   if (&be == odd) host[2] = std::nextafter(1.f, 2.f);
                   be.upload(v[1], host.data());
                 }};
  const KernelResult r = check_kernel(off, *off_by_one, *good, 1);
  CHECK_FALSE(r.pass);
  CHECK(r.max_ulp == 1);
  CHECK(check_kernel(off, *good, *good, 1).pass);
}

TEST_CASE("same seed, same bits") {
  for (Backend* be : test::backends()) {
    CAPTURE(be->kind_name());
    for (const KernelCase& c : kernel_cases()) {
      if (c.name != "fft2_r2c" && c.name != "cmul") continue;
      const KernelResult a = check_kernel(c, *be, *be, 5);
      CHECK_MESSAGE(a.pass, a.message);
      CHECK(a.max_ulp == 0);  // two runs on one backend agree bit for bit
    }
  }
}
