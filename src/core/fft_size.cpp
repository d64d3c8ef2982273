#include "core/fft_size.hpp"

#include "core/error.hpp"

namespace stinr {

int largest_prime_factor(int n) {
  int f = 1;
  for (int p = 2; p * p <= n; ++p)
    while (n % p == 0) {
      f = p;
      n /= p;
    }
  return n > 1 ? (n > f ? n : f) : f;
}

int fft_size(int n) {
  if (n < 1 || n > (1 << 24)) bad_input("fft_size: size " + std::to_string(n) + " out of range 1..2^24");
  for (int m = n + (n % 2); ; m += 2)
    if (largest_prime_factor(m) <= 7) return m;
}

}  // namespace stinr
