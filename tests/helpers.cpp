#define DOCTEST_CONFIG_IMPLEMENT
#include "helpers.hpp"

#include <cstdio>
#include <filesystem>

#include "backend/cpu_backend.hpp"
#include "backend/select.hpp"
#include "core/error.hpp"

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
