// Batched in-place 2-D real FFT on the packed layout of FftShape, on our own Stockham FFT
// (cpu_ref/fft_plan.hpp), vectorised across blocks of kLanes rows or columns.
//  rows:    a real row of length N is the complex sequence z_k = x_2k + i x_2k+1 of length
//           M = N/2; X_k = E_k + W^k O_k with E_k = (Z_k + conj Z_(M-k)) / 2,
//           O_k = (Z_k - conj Z_(M-k)) / 2i, W = e^(-2 pi i / N), k = 0..M. The inverse runs
//           the same steps backwards (without the halving, so the result is N x, unnormalised).
//  columns: complex FFTs of length ny down each of the M+1 spectrum columns.
// Threaded over blocks; every element's arithmetic is independent of the thread count.
#include <algorithm>
#include <cstring>
#include <vector>

#include "core/error.hpp"
#include "core/threads.hpp"
#include "cpu_ref/fft_plan.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {
namespace {

constexpr int kLanes = kFftLanes;

struct Scratch {
  std::vector<float> a, b, c, d;
  void fit(size_t n) {
    if (a.size() < n) a.resize(n), b.resize(n), c.resize(n), d.resize(n);
  }
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// Calls body(first row, lanes used, scratch) for each block of up to kLanes rows of the
// first `keep` rows of every plane, in parallel; scratch holds four [M][kLanes] arrays.
template <class Body>
void for_row_blocks(const FftShape& s, int keep, int M, Body&& body) {
  const size_t per_plane = size_t((keep + kLanes - 1) / kLanes);
  parallel_for(per_plane * size_t(s.batches), [&](size_t b0, size_t b1) {
    Scratch& t = scratch();
    t.fit(size_t(M) * kLanes);
    for (size_t blk = b0; blk < b1; ++blk) {
      const int y0 = int(blk % per_plane) * kLanes;
      body((blk / per_plane) * size_t(s.ny) + size_t(y0), std::min(kLanes, keep - y0), t);
    }
  });
}

void rows_forward(const FftShape& s, float* data) {
  const int M = s.nx / 2;
  const FftPlan1d& plan = fft_plan(M, false);
  const size_t stride = size_t(s.row_stride());
  // Rows below the data window are zero (FftShape's contract): their spectrum is zero.
  const int keep = s.window_h();
  for (int b = 0; b < s.batches && keep < s.ny; ++b)
    std::memset(data + b * s.plane_floats() + size_t(keep) * stride, 0, size_t(s.ny - keep) * stride * sizeof(float));
  for_row_blocks(s, keep, M, [&](size_t r0, int L, Scratch& t) {
    float *zr = t.a.data(), *zi = t.b.data();
    if (L < kLanes) std::fill(zr, zr + size_t(M) * kLanes, 0.f), std::fill(zi, zi + size_t(M) * kLanes, 0.f);
    for (int b = 0; b < L; ++b) {
      const float* row = data + (r0 + size_t(b)) * stride;
      for (int k = 0; k < M; ++k) {
        zr[size_t(k) * kLanes + b] = row[2 * k];
        zi[size_t(k) * kLanes + b] = row[2 * k + 1];
      }
    }
    fft_lanes(plan, zr, zi, t.c.data(), t.d.data());
    for (int k = 0; k <= M; ++k) {
      const size_t ik = size_t(k % M) * kLanes, ic = size_t((M - k) % M) * kLanes;
      const float wr = plan.rre[size_t(k)], wi = plan.rim[size_t(k)];
      for (int b = 0; b < L; ++b) {
        const float ar = zr[ik + b], ai = zi[ik + b], cr = zr[ic + b], ci = -zi[ic + b];
        const float er = 0.5f * (ar + cr), ei = 0.5f * (ai + ci);
        const float orr = 0.5f * (ai - ci), oi = -0.5f * (ar - cr);  // (Z_k - conj Z_(M-k)) / 2i
        float* row = data + (r0 + size_t(b)) * stride;
        row[2 * k] = er + (wr * orr - wi * oi);
        row[2 * k + 1] = ei + (wr * oi + wi * orr);
      }
    }
  });
}

void rows_inverse(const FftShape& s, float* data) {
  const int M = s.nx / 2;
  const FftPlan1d& plan = fft_plan(M, true);
  // Only rows inside the data window are transformed; the others are left as they are
  // (unspecified after an inverse, per FftShape).
  const int keep = s.window_h();
  const size_t stride = size_t(s.row_stride());
  for_row_blocks(s, keep, M, [&](size_t r0, int L, Scratch& t) {
    float *zr = t.a.data(), *zi = t.b.data();
    for (int k = 0; k < M; ++k) {
      const float wr = plan.rre[size_t(k)], wi = plan.rim[size_t(k)];  // W^-k
      for (int b = 0; b < L; ++b) {
        const float* row = data + (r0 + size_t(b)) * stride;
        const float ar = row[2 * k], ai = row[2 * k + 1], cr = row[2 * (M - k)], ci = -row[2 * (M - k) + 1];
        const float er = ar + cr, ei = ai + ci;
        const float dr = ar - cr, di = ai - ci;
        const float orr = dr * wr - di * wi, oi = dr * wi + di * wr;
        zr[size_t(k) * kLanes + b] = er - oi;  // Z_k = E_k + i O_k
        zi[size_t(k) * kLanes + b] = ei + orr;
      }
      for (int b = L; b < kLanes; ++b) zr[size_t(k) * kLanes + b] = zi[size_t(k) * kLanes + b] = 0.f;
    }
    fft_lanes(plan, zr, zi, t.c.data(), t.d.data());
    for (int b = 0; b < L; ++b) {
      float* row = data + (r0 + size_t(b)) * stride;
      for (int k = 0; k < M; ++k) {
        row[2 * k] = zr[size_t(k) * kLanes + b];
        row[2 * k + 1] = zi[size_t(k) * kLanes + b];
      }
      for (size_t x = size_t(s.nx); x < stride; ++x) row[x] = 0.f;  // padding carries no data
    }
  });
}

void columns(const FftShape& s, float* data, bool inverse) {
  const FftPlan1d& plan = fft_plan(s.ny, inverse);
  const int half = s.half();
  const size_t per_plane = size_t((half + kLanes - 1) / kLanes), stride = size_t(s.row_stride());
  parallel_for(per_plane * size_t(s.batches), [&](size_t u0, size_t u1) {
    Scratch& t = scratch();
    t.fit(size_t(s.ny) * kLanes);
    float *cr = t.a.data(), *ci = t.b.data();
    for (size_t u = u0; u < u1; ++u) {
      float* plane = data + (u / per_plane) * s.plane_floats();
      const int c0 = int(u % per_plane) * kLanes, L = std::min(kLanes, half - c0);
      for (int y = 0; y < s.ny; ++y) {
        const float* src = plane + size_t(y) * stride + 2 * size_t(c0);
        for (int b = 0; b < kLanes; ++b) {
          cr[size_t(y) * kLanes + b] = b < L ? src[2 * b] : 0.f;
          ci[size_t(y) * kLanes + b] = b < L ? src[2 * b + 1] : 0.f;
        }
      }
      fft_lanes(plan, cr, ci, t.c.data(), t.d.data());
      for (int y = 0; y < s.ny; ++y) {
        float* dst = plane + size_t(y) * stride + 2 * size_t(c0);
        for (int b = 0; b < L; ++b) {
          dst[2 * b] = cr[size_t(y) * kLanes + b];
          dst[2 * b + 1] = ci[size_t(y) * kLanes + b];
        }
      }
    }
  });
}

void check(const FftShape& s) {
  if (s.nx < 2 || s.nx % 2 || s.ny < 1 || s.batches < 1)
    bad_input("cpu FFT: nx must be even and >= 2, ny and batches >= 1");
}

}  // namespace

void fft2_r2c(const FftShape& s, float* data) {
  check(s);
  rows_forward(s, data);
  columns(s, data, false);
}

void fft2_c2r(const FftShape& s, float* data) {
  check(s);
  columns(s, data, true);
  rows_inverse(s, data);
}

void fft2_complex(int ny, int nx, float* re, float* im, bool inverse) {
  if (ny < 1 || nx < 1) bad_input("fft2_complex: sizes must be >= 1");
  // One pass per axis: gather kLanes lines into [n][kLanes], transform, scatter back.
  auto axis = [&](int n, int lines, size_t elem_stride, size_t line_stride) {
    const FftPlan1d& plan = fft_plan(n, inverse);
    parallel_for(size_t((lines + kLanes - 1) / kLanes), [&](size_t b0, size_t b1) {
      Scratch& t = scratch();
      t.fit(size_t(n) * kLanes);
      for (size_t blk = b0; blk < b1; ++blk) {
        const int l0 = int(blk) * kLanes, L = std::min(kLanes, lines - l0);
        for (int i = 0; i < n; ++i)
          for (int b = 0; b < kLanes; ++b) {
            const size_t src = size_t(i) * elem_stride + size_t(l0 + b) * line_stride;
            t.a[size_t(i) * kLanes + b] = b < L ? re[src] : 0.f;
            t.b[size_t(i) * kLanes + b] = b < L ? im[src] : 0.f;
          }
        fft_lanes(plan, t.a.data(), t.b.data(), t.c.data(), t.d.data());
        for (int i = 0; i < n; ++i)
          for (int b = 0; b < L; ++b) {
            const size_t dst = size_t(i) * elem_stride + size_t(l0 + b) * line_stride;
            re[dst] = t.a[size_t(i) * kLanes + b];
            im[dst] = t.b[size_t(i) * kLanes + b];
          }
      }
    });
  };
  axis(nx, ny, 1, size_t(nx));  // rows
  axis(ny, nx, size_t(nx), 1);  // columns
}

}  // namespace stinr::cpu_ref
