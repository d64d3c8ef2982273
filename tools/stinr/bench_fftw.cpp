#include "bench_fftw.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <vector>

#include "recon/diffuser_model.hpp"

namespace stinr::cli {
namespace {

using Plan = void*;
constexpr unsigned kMeasure = 0;  // FFTW_MEASURE

struct Api {
  Plan (*r2c)(int, int, float*, float*, unsigned);  // fftwf_plan_dft_r2c_2d (complex as float pairs)
  Plan (*c2r)(int, int, float*, float*, unsigned);
  void (*exec_r2c)(Plan, float*, float*);
  void (*exec_c2r)(Plan, float*, float*);
  void (*destroy)(Plan);
  void* (*malloc_)(size_t);
  void (*free_)(void*);
};

class Impl final : public FftwConv {
 public:
  explicit Impl(Api a) : api_(a) {}
  double median_ms(const Video& psf, const FftShape& s, int repeats) override {
    const int C = psf.shape.channels, H = psf.shape.height, W = psf.shape.width;
    const std::vector<float> K = psf_spectrum(psf, s);
    const size_t pf = s.plane_floats();
    float* work = static_cast<float*>(api_.malloc_(pf * size_t(C) * 4));
    Plan fwd = api_.r2c(s.ny, s.nx, work, work, kMeasure);
    Plan inv = api_.c2r(s.ny, s.nx, work, work, kMeasure);
    std::vector<float> x(size_t(C) * H * W, 0.5f), y(x.size());
    auto conv = [&](const std::vector<float>& in, std::vector<float>& out, bool conj) {
      for (int c = 0; c < C; ++c) {
        float* p = work + size_t(c) * pf;
        std::memset(p, 0, pf * 4);
        for (int r = 0; r < H; ++r) std::memcpy(p + size_t(r) * s.row_stride(), &in[(size_t(c) * H + r) * W], size_t(W) * 4);
        api_.exec_r2c(fwd, p, p);
        const float* k = K.data() + size_t(c) * pf;
        const float sign = conj ? -1.f : 1.f;
        for (size_t i = 0; i < pf / 2; ++i) {
          const float sr = p[2 * i], si = p[2 * i + 1], kr = k[2 * i], ki = sign * k[2 * i + 1];
          p[2 * i] = sr * kr - si * ki;
          p[2 * i + 1] = sr * ki + si * kr;
        }
        api_.exec_c2r(inv, p, p);
        for (int r = 0; r < H; ++r) std::memcpy(&out[(size_t(c) * H + r) * W], p + size_t(r) * s.row_stride(), size_t(W) * 4);
      }
    };
    std::vector<double> t;
    for (int i = 0; i < repeats + 1; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      conv(x, y, false);
      conv(y, x, true);
      if (i) t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    api_.destroy(fwd);
    api_.destroy(inv);
    api_.free_(work);
    std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
    return t[t.size() / 2];
  }

 private:
  Api api_;
};

}  // namespace

std::unique_ptr<FftwConv> FftwConv::open(std::string* why) {
  void* h = dlopen("libfftw3f.so.3", RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    if (why) *why = "libfftw3f.so.3 not installed (apt-get install libfftw3-single3)";
    return nullptr;
  }
  Api a;
  bool ok = true;
  auto sym = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(h, name));
    ok = ok && fn;
  };
  sym(a.r2c, "fftwf_plan_dft_r2c_2d");
  sym(a.c2r, "fftwf_plan_dft_c2r_2d");
  sym(a.exec_r2c, "fftwf_execute_dft_r2c");
  sym(a.exec_c2r, "fftwf_execute_dft_c2r");
  sym(a.destroy, "fftwf_destroy_plan");
  sym(a.malloc_, "fftwf_malloc");
  sym(a.free_, "fftwf_free");
  if (!ok) {
    if (why) *why = "libfftw3f.so.3 lacks the expected symbols";
    return nullptr;
  }
  return std::make_unique<Impl>(a);
}

}  // namespace stinr::cli
