// The convolutions' geometry (Conv2dParams in src/ops/udn_params.hpp), shared by
// shaders/conv2d*.comp; mirrors the helpers of src/cpu_ref/conv2d.cpp.

// Reflection padding: -1 -> 1, n -> n - 2.
int stinr_reflect(int i, int n) { return i < 0 ? -i : (i >= n ? 2 * (n - 1) - i : i); }

// The padded positions that reflect onto y in a line of n, ascending, among [-pad, hi]: -y,
// y, 2 (n - 1) - y where they apply. Returns how many (at most 3).
int stinr_sources(int y, int n, int pad, int hi, out int r[3]) {
  int c = 0;
  if (y > 0 && y <= pad) r[c++] = -y;
  r[c++] = y;
  if (y < n - 1 && 2 * (n - 1) - y <= hi) r[c++] = 2 * (n - 1) - y;
  return c;
}
