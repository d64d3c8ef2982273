#pragma once
// Complex FFTs of length n, vectorised across a batch: data are split real/imaginary arrays
// laid out [n][lanes] (element i of lane b at i * lanes + b), so every inner loop runs over
// contiguous lanes and vectorises without reordering any lane's arithmetic. Stockham autosort
// (natural order in and out), radices 4, 2, 3, 5, 7. Unnormalised in both directions.
#include <vector>

namespace stinr::cpu_ref {

constexpr int kFftLanes = 32;  // transforms per call; unused lanes are the caller's (zero them)

struct FftPlan1d {
  int n = 1;
  bool inverse = false;
  struct Stage {
    int radix, ns;                // radix p and the product of the radices before it
    std::vector<float> wre, wim;  // twiddles w^(r k), k < ns, r < p, at [k * p + r]
  };
  std::vector<Stage> stages;
  std::vector<float> rre, rim;  // real-FFT post/pre-processing twiddles e^(-+2 pi i k / 2n)
};

// Plans are built once per (n, direction) and shared (read-only) by all threads.
const FftPlan1d& fft_plan(int n, bool inverse);

// In place on re/im [n][kFftLanes]; sre/sim are scratch of the same size.
void fft_lanes(const FftPlan1d& p, float* re, float* im, float* sre, float* sim);

}  // namespace stinr::cpu_ref
