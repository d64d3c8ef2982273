#define DOCTEST_CONFIG_IMPLEMENT
#include "helpers.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "backend/cpu_backend.hpp"
#include "backend/select.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"

namespace stinr::test {
namespace {
std::unique_ptr<Backend>& cpu_ptr() {
  static std::unique_ptr<Backend> b = make_cpu_backend();
  return b;
}
std::unique_ptr<Backend>& vk_ptr() {
  static std::unique_ptr<Backend> b = [] {
    try {
      auto ob = open_backend({"vulkan"});
      return std::move(ob.backend);
    } catch (const Error& e) {
      std::fprintf(stderr, "tests: no Vulkan backend (%s): Vulkan cases skipped\n", e.what());
      return std::unique_ptr<Backend>();
    }
  }();
  return b;
}
}  // namespace

Backend& cpu() { return *cpu_ptr(); }
Backend* vulkan() { return vk_ptr().get(); }
std::vector<Backend*> backends() {
  std::vector<Backend*> v{&cpu()};
  if (vulkan()) v.push_back(vulkan());
  return v;
}
std::string tmp_dir(const std::string& name) {
  const auto p = std::filesystem::path(STINR_TEST_TMP) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

std::vector<double> dense_solve(std::vector<double> M, std::vector<double> v, int n) {
  for (int c = 0; c < n; ++c) {
    int piv = c;
    for (int r = c + 1; r < n; ++r)
      if (std::fabs(M[size_t(r) * n + c]) > std::fabs(M[size_t(piv) * n + c])) piv = r;
    for (int k = 0; k < n; ++k) std::swap(M[size_t(c) * n + k], M[size_t(piv) * n + k]);
    std::swap(v[size_t(c)], v[size_t(piv)]);
    for (int r = c + 1; r < n; ++r) {
      const double f = M[size_t(r) * n + c] / M[size_t(c) * n + c];
      for (int k = c; k < n; ++k) M[size_t(r) * n + k] -= f * M[size_t(c) * n + k];
      v[size_t(r)] -= f * v[size_t(c)];
    }
  }
  std::vector<double> x(static_cast<size_t>(n));
  for (int r = n - 1; r >= 0; --r) {
    double s = v[size_t(r)];
    for (int k = r + 1; k < n; ++k) s -= M[size_t(r) * n + k] * x[size_t(k)];
    x[size_t(r)] = s / M[size_t(r) * n + r];
  }
  return x;
}

Video random_psf(int h, int w, uint64_t seed) {
  Video p(Shape{1, 1, h, w});
  Rng rng(seed);
  for (auto& v : p.data) v = rng.uniform();
  double s = 0;
  for (float v : p.data) s += v;
  for (auto& v : p.data) v = float(v / s);
  return p;
}

}  // namespace stinr::test

int main(int argc, char** argv) {
  doctest::Context ctx(argc, argv);
  const int rc = ctx.run();
  // Every Vulkan validation error fails the run, whichever test caused it.
  if (auto* vk = stinr::test::vulkan()) {
    const long errs = stinr::validation_errors(*vk);
    if (errs > 0) {
      std::fprintf(stderr, "tests: %ld Vulkan validation error(s)\n", errs);
      return rc ? rc : 1;
    }
  }
  return rc;
}
