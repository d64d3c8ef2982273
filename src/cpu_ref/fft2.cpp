// Batched in-place 2-D real FFT with kissfft (BSD-3; see docs/architecture.md for why not
// FFTW). Rows: real <-> half spectrum with kiss_fftr; columns: complex FFT of length ny with
// kiss_fft over each of the nx/2+1 spectrum columns. Threaded over rows, then over columns.
#include <kiss_fft.h>
#include <kiss_fftr.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <vector>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {
namespace {

// kiss_fftr keeps scratch inside its cfg, so cfgs are per thread; cached per (n, inverse).
struct CfgCache {
  std::map<std::pair<int, int>, void*> r, c;
  ~CfgCache() {
    for (auto& [k, v] : r) kiss_fftr_free(v);
    for (auto& [k, v] : c) kiss_fft_free(v);
  }
  kiss_fftr_cfg real(int n, int inv) {
    auto& v = r[{n, inv}];
    if (!v) v = kiss_fftr_alloc(n, inv, nullptr, nullptr);
    return static_cast<kiss_fftr_cfg>(v);
  }
  kiss_fft_cfg cpx(int n, int inv) {
    auto& v = c[{n, inv}];
    if (!v) v = kiss_fft_alloc(n, inv, nullptr, nullptr);
    return static_cast<kiss_fft_cfg>(v);
  }
};
CfgCache& cache() {
  thread_local CfgCache c;
  return c;
}

void rows(const FftShape& s, float* data, bool inverse) {
  const size_t nrows = size_t(s.batches) * s.ny, stride = s.row_stride();
  parallel_for(nrows, [&](size_t r0, size_t r1) {
    kiss_fftr_cfg cfg = cache().real(s.nx, inverse);
    std::vector<float> real(size_t(s.nx));
    std::vector<kiss_fft_cpx> cpx(size_t(s.half()));
    for (size_t r = r0; r < r1; ++r) {
      float* row = data + r * stride;
      if (!inverse) {
        std::memcpy(real.data(), row, real.size() * sizeof(float));
        kiss_fftr(cfg, real.data(), cpx.data());
        std::memcpy(row, cpx.data(), cpx.size() * sizeof(kiss_fft_cpx));
      } else {
        std::memcpy(cpx.data(), row, cpx.size() * sizeof(kiss_fft_cpx));
        kiss_fftri(cfg, cpx.data(), real.data());
        std::memcpy(row, real.data(), real.size() * sizeof(float));
        row[s.nx] = 0.f;  // padding columns carry no data after an inverse
        if (stride > size_t(s.nx) + 1) row[s.nx + 1] = 0.f;
      }
    }
  }, 8);
}

void columns(const FftShape& s, float* data, bool inverse) {
  const size_t half = s.half(), ncols = size_t(s.batches) * half;
  static_assert(sizeof(kiss_fft_cpx) == 2 * sizeof(float));
  parallel_for(ncols, [&](size_t c0, size_t c1) {
    kiss_fft_cfg cfg = cache().cpx(s.ny, inverse);
    std::vector<kiss_fft_cpx> out(size_t(s.ny));
    for (size_t c = c0; c < c1; ++c) {
      const size_t b = c / half, k = c % half;
      auto* col = reinterpret_cast<kiss_fft_cpx*>(data + b * s.plane_floats()) + k;
      kiss_fft_stride(cfg, col, out.data(), int(half));
      for (int y = 0; y < s.ny; ++y) col[size_t(y) * half] = out[size_t(y)];
    }
  }, 4);
}

}  // namespace

void fft2_r2c(const FftShape& s, float* data) {
  rows(s, data, false);
  columns(s, data, false);
}

void fft2_c2r(const FftShape& s, float* data) {
  columns(s, data, true);
  rows(s, data, true);
}

}  // namespace stinr::cpu_ref
