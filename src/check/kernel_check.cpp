#include "check/kernel_check.hpp"

#include <cmath>
#include <cstring>

#include "core/rng.hpp"

namespace stinr {
namespace {

constexpr size_t kGuard = 64;  // floats each side: 256 bytes keeps views aligned for Vulkan
constexpr uint32_t kGuardBits = 0x7FA5A5A5u;     // a NaN no op produces
constexpr uint32_t kUnwrittenBits = 0x7FC0DEADu;  // fills Out buffers: an unwritten element is NaN

float from_bits(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
uint32_t to_bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

struct Run {
  std::vector<std::vector<float>> out;  // each buffer with its guards
  std::string error;
};

size_t lead(const KernelCase& c) { return c.offset_zero ? 0 : kGuard; }

Run run_on(const KernelCase& c, Backend& be, const std::vector<std::vector<float>>& init) {
  Run r;
  std::vector<BufferPtr> bufs;
  std::vector<View> views;
  for (size_t i = 0; i < c.buffers.size(); ++i) {
    bufs.push_back(be.alloc(init[i].size()));
    be.upload(*bufs.back(), init[i].data());
    views.emplace_back(*bufs.back(), lead(c), c.buffers[i].count);
  }
  c.run(be, views);
  for (size_t i = 0; i < bufs.size(); ++i) {
    std::vector<float> host(init[i].size());
    be.download(*bufs[i], host.data());
    r.out.push_back(std::move(host));
  }
  return r;
}

}  // namespace

uint64_t ulp_distance(float a, float b) {
  // Monotone in the float value, with -0 one step below +0 (their bits differ).
  auto key = [](float f) {
    const uint32_t u = to_bits(f);
    return (u & 0x80000000u) ? -int64_t(u & 0x7fffffffu) - 1 : int64_t(u);
  };
  const int64_t d = key(a) - key(b);
  return uint64_t(d < 0 ? -d : d);
}

bool reference_arithmetic(BackendKind kind, const std::string& device_name) {
  return kind == BackendKind::Cpu || device_name.find("llvmpipe") != std::string::npos;
}

Parity parity_on(const KernelCase& c, BackendKind kind, const std::string& device_name) {
  return c.parity == Parity::Exact && c.device_bound > 0 && !reference_arithmetic(kind, device_name) ? Parity::Bounded
                                                                                                     : c.parity;
}

double bound_on(const KernelCase& c, BackendKind kind, const std::string& device_name) {
  if (parity_on(c, kind, device_name) == Parity::Exact) return 0.0;
  return c.parity == Parity::Bounded ? c.bound : c.device_bound;
}

KernelResult check_kernel(const KernelCase& c, Backend& test, Backend& ref, uint64_t seed) {
  KernelResult res;
  res.name = c.name;
  res.variant = c.variant;
  res.parity = parity_on(c, test.kind(), test.device_name());
  res.bound = bound_on(c, test.kind(), test.device_name());
  std::vector<std::vector<float>> init;
  for (size_t i = 0; i < c.buffers.size(); ++i) {
    const BufSpec& b = c.buffers[i];
    std::vector<float> v(b.count + lead(c) + kGuard, from_bits(kGuardBits));
    std::vector<float> body(b.count);
    const uint64_t s = seed * 1000003u + i;
    if (b.role == Role::Out) {
      std::fill(body.begin(), body.end(), from_bits(kUnwrittenBits));
    } else if (b.fill) {
      b.fill(body, s);
    } else {
      Rng rng(s);
      for (auto& x : body) x = rng.uniform(-1.f, 1.f);
    }
    std::copy(body.begin(), body.end(), v.begin() + long(lead(c)));
    init.push_back(std::move(v));
  }
  const std::string where = c.name + " [" + c.variant + "] seed " + std::to_string(seed);
  Run t = run_on(c, test, init), r = run_on(c, ref, init);
  for (size_t i = 0; i < c.buffers.size(); ++i) {
    const size_t n = c.buffers[i].count;
    for (const Run* run : {&t, &r}) {
      const std::string who = run == &t ? test.kind_name() : "cpu_ref";
      const size_t L = lead(c);
      for (size_t g = 0; g < kGuard; ++g)
        if ((g < L && to_bits(run->out[i][g]) != kGuardBits) || to_bits(run->out[i][L + n + g]) != kGuardBits) {
          res.message = where + ": buffer " + std::to_string(i) + " guard zone overwritten on " + who;
          return res;
        }
    }
    if (c.buffers[i].role == Role::In) continue;
    double max_err = 0, max_ref = 0;
    for (size_t k = 0; k < n; ++k) {
      const float a = t.out[i][lead(c) + k], b = r.out[i][lead(c) + k];
      if (!std::isfinite(a) || !std::isfinite(b)) {
        res.message = where + ": buffer " + std::to_string(i) + " element " + std::to_string(k) + " is " +
                      (std::isfinite(a) ? "cpu_ref" : test.kind_name()) + " non-finite (or never written)";
        return res;
      }
      res.max_ulp = std::max(res.max_ulp, ulp_distance(a, b));
      max_err = std::max(max_err, std::fabs(double(a) - double(b)));
      max_ref = std::max(max_ref, std::fabs(double(b)));
    }
    res.max_rel_err = std::max(res.max_rel_err, max_ref > 0 ? max_err / max_ref : max_err);
  }
  if (res.parity == Parity::Exact) {
    res.pass = res.max_ulp == 0;
    if (!res.pass) res.message = where + ": exact op differs by up to " + std::to_string(res.max_ulp) + " ULP";
  } else {
    res.pass = res.max_rel_err <= res.bound;
    if (!res.pass)
      res.message = where + ": relative error " + std::to_string(res.max_rel_err) + " above bound " +
                    std::to_string(res.bound);
  }
  return res;
}

}  // namespace stinr
