// The kernel check on every registered case, and checks of the check itself.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "backend/cpu_backend.hpp"
#include "check/kernel_check.hpp"
#include "core/error.hpp"
#include "helpers.hpp"
#include "stinr_spirv.hpp"

using namespace stinr;

namespace {
std::set<std::string> op_names() {
  std::set<std::string> ops;
#define STINR_OP_NAME(name, P, decl, args, ...) ops.insert(#name);
  STINR_BACKEND_OPS(STINR_OP_NAME)
#undef STINR_OP_NAME
  return ops;
}
}  // namespace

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
      if (r.parity == Parity::Exact) CHECK(r.max_ulp == 0);
      else CHECK(r.max_rel_err <= r.bound);
      // lavapipe is the CI reference: every op that is exact anywhere is exact on it.
      if (reference_arithmetic(vk->kind(), vk->device_name())) CHECK(r.parity == c.parity);
    }
}

TEST_CASE("the op list, the kernel-check cases and the embedded SPIR-V modules name the same kernels") {
  // A shader without a case is never checked; a case or an op without a shader cannot run on Vulkan.
  const std::set<std::string> ops = op_names();
  std::set<std::string> cases, modules;
  for (const KernelCase& c : kernel_cases()) cases.insert(c.name);
  for (const auto& m : spirv::modules) modules.insert(m.name);
  // The FFT's cases check VkFFT's plans (FftPlan), which have no shader of ours.
  CHECK(cases.erase("fft2_r2c") == 1);
  CHECK(cases.erase("fft2_c2r") == 1);
  CHECK(cases == ops);
  CHECK(modules == ops);
}

TEST_CASE("every op refuses a short view of each of its buffers, the same way on both backends") {
  // The view checks come from the op list's sizes (ops/op_params.hpp): an empty view of any
  // buffer an op reads or writes is BadInput naming the op, before anything runs.
  std::vector<Backend*> backends = {&test::cpu()};
  if (Backend* vk = test::vulkan()) backends.push_back(vk);
  const std::set<std::string> ops = op_names();
  std::set<std::string> seen;
  for (const KernelCase& c : kernel_cases()) {
    if (c.offset_zero || !seen.insert(c.name).second) continue;  // the FFT's plans; one case per op
    for (Backend* be : backends)
      for (size_t i = 0; i < c.buffers.size(); ++i) {
        CAPTURE(c.name);
        CAPTURE(c.variant);
        CAPTURE(be->kind_name());
        CAPTURE(i);
        std::vector<BufferPtr> bufs;
        std::vector<View> views;
        for (const BufSpec& b : c.buffers) {
          bufs.push_back(be->alloc(b.count));
          views.emplace_back(*bufs.back());
        }
        views[i] = View(*bufs[i], 0, 0);
        std::string message;
        try {
          c.run(*be, views);
        } catch (const Error& e) {
          message = e.what();
        }
        // The op named, or the next one a case runs (hash_encode_backward's gradient is
        // hash_grad_finalize's output).
        CHECK(ops.count(message.substr(0, message.find(' '))) == 1);
        CHECK(message.find(" view holds 0 floats, op needs ") != std::string::npos);
      }
  }
  CHECK(seen.size() > 30);
}

TEST_CASE("a Vulkan buffer freed while work recorded on it is unsubmitted: that work runs first") {
  // An op that throws after earlier ones were recorded unwinds and frees their buffers before
  // any sync; the batch must not be submitted later naming freed memory.
  Backend* vk = test::vulkan();
  if (!vk) {
    MESSAGE("skipped: no Vulkan device");
    return;
  }
  const uint32_t n = 4096;
  BufferPtr y = vk->alloc(n);
  std::vector<float> host(n, 1.f), out(n);
  vk->upload(*y, host.data());
  {
    BufferPtr x = vk->alloc(n);
    vk->upload(*x, host.data());
    vk->axpby({n, 2.f, 3.f}, *x, *y);  // recorded, not yet run
  }
  vk->download(*y, out.data());
  CHECK(out == std::vector<float>(n, 5.f));
}

TEST_CASE("parity per device: ops on division or sqrt are exact on the reference devices, bounded on a GPU") {
  // Every shader that calls sqrt, fma or a transcendental has a device bound on each of its cases,
  // and only those: the rest are additions and multiplications in a fixed order, exact anywhere.
  std::set<std::string> uses_rounding;
  for (const auto& e : std::filesystem::directory_iterator(STINR_SOURCE_DIR "/shaders")) {
    if (e.path().extension() != ".comp") continue;
    std::ifstream f(e.path());
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    for (const char* fn : {"sqrt(", "exp(", "log(", "pow(", "inversesqrt(", "fma("})
      if (text.find(fn) != std::string::npos) uses_rounding.insert(e.path().stem().string());
  }
  CHECK(uses_rounding.count("adam") == 1);
  for (const KernelCase& c : kernel_cases()) {
    CAPTURE(c.name);
    CAPTURE(c.variant);
    CHECK((c.device_bound > 0) == (uses_rounding.count(c.name) == 1 && c.parity == Parity::Exact));
    CHECK(parity_on(c, BackendKind::Cpu, "cpu") == c.parity);
    CHECK(parity_on(c, BackendKind::Vulkan, "llvmpipe (LLVM 15.0.6, 256 bits)") == c.parity);
    const Parity gpu = parity_on(c, BackendKind::Vulkan, "NVIDIA H100 80GB HBM3");
    CHECK(gpu == (c.device_bound > 0 ? Parity::Bounded : c.parity));
    if (gpu == Parity::Bounded) CHECK(bound_on(c, BackendKind::Vulkan, "NVIDIA H100 80GB HBM3") > 0);
  }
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
