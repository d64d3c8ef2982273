#pragma once
// FFT sizes for linear (not circular) convolution. A size n of signal plus kernel support is
// padded to the smallest even m >= n whose prime factors are all in {2, 3, 5, 7}: the CPU FFT has
// fast butterflies for these, and VkFFT on lavapipe returns zeros for factors above 13.
namespace stinr {

int fft_size(int n);
int largest_prime_factor(int n);

}  // namespace stinr
