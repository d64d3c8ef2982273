#include "cpu_ref/fft_plan.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "core/error.hpp"

namespace stinr::cpu_ref {
namespace {

// Eight lanes at a time. GCC's vector extension lowers to AVX2 or to two SSE registers per
// clone; every operation is elementwise IEEE arithmetic, so each lane computes exactly what
// scalar code would (and the auto-vectoriser's alias versioning kept falling back to scalar).
typedef float vf __attribute__((vector_size(32)));
constexpr int kV = 8;
[[gnu::always_inline]] inline vf load(const float* p) {
  vf v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store(float* p, vf v) { std::memcpy(p, &v, sizeof v); }

// The P-point DFT of one vector of lanes: x (twiddled inputs) -> y. sgn: the sign of i in the
// exponent; cosv, sinv: cos and sin of 2 pi r / P (odd P).
template <int P>
[[gnu::always_inline]] inline void butterfly(const vf* xr, const vf* xi, vf* yr, vf* yi, float sgn, const float* cosv,
                                             const float* sinv) {
  if constexpr (P == 2) {
    yr[0] = xr[0] + xr[1];
    yi[0] = xi[0] + xi[1];
    yr[1] = xr[0] - xr[1];
    yi[1] = xi[0] - xi[1];
  } else if constexpr (P == 4) {
    const vf t0r = xr[0] + xr[2], t0i = xi[0] + xi[2];
    const vf t1r = xr[0] - xr[2], t1i = xi[0] - xi[2];
    const vf t2r = xr[1] + xr[3], t2i = xi[1] + xi[3];
    // (x1 - x3) times sgn * i
    const vf t3r = -sgn * (xi[1] - xi[3]), t3i = sgn * (xr[1] - xr[3]);
    yr[0] = t0r + t2r;
    yi[0] = t0i + t2i;
    yr[1] = t1r + t3r;
    yi[1] = t1i + t3i;
    yr[2] = t0r - t2r;
    yi[2] = t0i - t2i;
    yr[3] = t1r - t3r;
    yi[3] = t1i - t3i;
  } else {
    // Odd prime P: y_k = A_k + sgn i B_k, y_(P-k) = A_k - sgn i B_k with
    // A_k = x_0 + sum_r cos(2 pi r k / P)(x_r + x_(P-r)), B_k = sum_r sin(2 pi r k / P)(x_r - x_(P-r)).
    constexpr int H = (P - 1) / 2;
    vf pr[H], pi[H], qr[H], qi[H];
    vf y0r = xr[0], y0i = xi[0];
    for (int r = 1; r <= H; ++r) {
      pr[r - 1] = xr[r] + xr[P - r];
      pi[r - 1] = xi[r] + xi[P - r];
      qr[r - 1] = xr[r] - xr[P - r];
      qi[r - 1] = xi[r] - xi[P - r];
      y0r = y0r + pr[r - 1];
      y0i = y0i + pi[r - 1];
    }
    yr[0] = y0r;
    yi[0] = y0i;
    for (int kk = 1; kk <= H; ++kk) {
      vf ar = xr[0], ai = xi[0], br = {}, bi = {};
      for (int r = 1; r <= H; ++r) {
        const float c = cosv[(r * kk) % P], s = sinv[(r * kk) % P];
        ar = ar + c * pr[r - 1];
        ai = ai + c * pi[r - 1];
        br = br + s * qr[r - 1];
        bi = bi + s * qi[r - 1];
      }
      // sgn i (br + i bi) = (-sgn bi, sgn br)
      yr[kk] = ar - sgn * bi;
      yi[kk] = ai + sgn * br;
      yr[P - kk] = ar + sgn * bi;
      yi[P - kk] = ai - sgn * br;
    }
  }
}

// One radix-P pass of the Stockham algorithm (Govindaraju et al. 2008, "High performance
// discrete Fourier transforms on graphics processors"): for j < m = n / P with k = j mod ns,
// v_r = in[j + r m] * w^(r k), v = DFT_P(v), out[(j / ns) ns P + k + r ns] = v_r.
template <int P>
[[gnu::always_inline]] inline void pass(const FftPlan1d::Stage& st, int n, bool inverse, const float* ire,
                                        const float* iim, float* ore, float* oim, const float* cosv,
                                        const float* sinv) {
  constexpr int lanes = kFftLanes;
  static_assert(lanes % kV == 0);
  const int m = n / P, ns = st.ns;
  const float sgn = inverse ? 1.f : -1.f;  // the sign of i in the exponent
  const size_t in_step = size_t(m) * lanes, out_step = size_t(ns) * lanes;
  for (int j = 0; j < m; ++j) {
    const int k = j % ns;
    float wr[P], wi[P];
    for (int r = 0; r < P; ++r) {
      wr[r] = st.wre[size_t(k) * P + r];
      wi[r] = st.wim[size_t(k) * P + r];
    }
    const float* sr = ire + size_t(j) * lanes;
    const float* si = iim + size_t(j) * lanes;
    float* dr0 = ore + (size_t(j / ns) * ns * P + size_t(k)) * lanes;
    float* di0 = oim + (size_t(j / ns) * ns * P + size_t(k)) * lanes;
    for (int b = 0; b < lanes; b += kV) {
      vf xr[P], xi[P];
      xr[0] = load(sr + b);
      xi[0] = load(si + b);
      for (int r = 1; r < P; ++r) {
        const vf a = load(sr + size_t(r) * in_step + b), c = load(si + size_t(r) * in_step + b);
        xr[r] = a * wr[r] - c * wi[r];
        xi[r] = a * wi[r] + c * wr[r];
      }
      vf yr[P], yi[P];
      butterfly<P>(xr, xi, yr, yi, sgn, cosv, sinv);
      for (int r = 0; r < P; ++r) {
        store(dr0 + size_t(r) * out_step + b, yr[r]);
        store(di0 + size_t(r) * out_step + b, yi[r]);
      }
    }
  }
}

std::vector<int> factor(int n) {
  std::vector<int> f;
  while (n % 4 == 0) { f.push_back(4); n /= 4; }
  while (n % 2 == 0) { f.push_back(2); n /= 2; }
  for (int p : {3, 5, 7})
    while (n % p == 0) { f.push_back(p); n /= p; }
  if (n != 1) bad_input("cpu FFT: length has a prime factor above 7 (use fft_size())");
  return f;
}

}  // namespace

const FftPlan1d& fft_plan(int n, bool inverse) {
  static std::mutex mu;
  static std::map<std::pair<int, bool>, std::unique_ptr<FftPlan1d>> cache;
  std::lock_guard<std::mutex> lk(mu);
  auto& slot = cache[{n, inverse}];
  if (slot) return *slot;
  if (n < 1) bad_input("cpu FFT: length must be >= 1");
  auto p = std::make_unique<FftPlan1d>();
  p->n = n;
  p->inverse = inverse;
  const double sgn = inverse ? 1.0 : -1.0;
  int ns = 1;
  for (int radix : factor(n)) {
    FftPlan1d::Stage st{radix, ns, {}, {}};
    st.wre.resize(size_t(ns) * radix);
    st.wim.resize(size_t(ns) * radix);
    for (int k = 0; k < ns; ++k)
      for (int r = 0; r < radix; ++r) {
        const double a = sgn * 2 * M_PI * double(r) * k / (double(ns) * radix);
        st.wre[size_t(k) * radix + r] = float(std::cos(a));
        st.wim[size_t(k) * radix + r] = float(std::sin(a));
      }
    p->stages.push_back(std::move(st));
    ns *= radix;
  }
  p->rre.resize(size_t(n) + 1);
  p->rim.resize(size_t(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double a = sgn * M_PI * k / n;  // e^(-+ 2 pi i k / (2n)): the real-FFT twiddle
    p->rre[size_t(k)] = float(std::cos(a));
    p->rim[size_t(k)] = float(std::sin(a));
  }
  slot = std::move(p);
  return *slot;
}

// Built for AVX2 and for the baseline ISA, chosen at run time. Lanes never mix, so the vector
// width cannot change any lane's arithmetic: both clones give the same bits.
__attribute__((target_clones("avx2", "default")))
void fft_lanes(const FftPlan1d& p, float* re, float* im, float* sre, float* sim) {
  constexpr int lanes = kFftLanes;
  float *ar = re, *ai = im, *br = sre, *bi = sim;
  for (const auto& st : p.stages) {
    float cosv[8], sinv[8];
    for (int t = 0; t < st.radix; ++t) {
      cosv[t] = float(std::cos(2 * M_PI * t / st.radix));
      sinv[t] = float(std::sin(2 * M_PI * t / st.radix));
    }
    switch (st.radix) {
      case 2: pass<2>(st, p.n, p.inverse, ar, ai, br, bi, cosv, sinv); break;
      case 3: pass<3>(st, p.n, p.inverse, ar, ai, br, bi, cosv, sinv); break;
      case 4: pass<4>(st, p.n, p.inverse, ar, ai, br, bi, cosv, sinv); break;
      case 5: pass<5>(st, p.n, p.inverse, ar, ai, br, bi, cosv, sinv); break;
      case 7: pass<7>(st, p.n, p.inverse, ar, ai, br, bi, cosv, sinv); break;
    }
    std::swap(ar, br);
    std::swap(ai, bi);
  }
  if (ar != re) {  // an odd number of passes left the result in the scratch arrays
    const size_t total = size_t(p.n) * lanes;
    for (size_t i = 0; i < total; ++i) {
      re[i] = ar[i];
      im[i] = ai[i];
    }
  }
}

}  // namespace stinr::cpu_ref
