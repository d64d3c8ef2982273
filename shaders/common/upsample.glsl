// The bilinear x2 upsampling's taps (UpsampleParams in src/ops/udn_params.hpp), shared by
// shaders/upsample2x*.comp; mirrors the helpers of src/cpu_ref/udn_layers.cpp.

// Output index Y of an axis of n sources: its two (source, weight) taps.
void stinr_taps(int Y, int n, out int src[2], out float wt[2]) {
  const int y = Y / 2;
  if (Y % 2 == 0) {
    src[0] = max(y - 1, 0); src[1] = y; wt[0] = 0.25; wt[1] = 0.75;
  } else {
    src[0] = y; src[1] = min(y + 1, n - 1); wt[0] = 0.75; wt[1] = 0.25;
  }
}

// The outputs of an axis that read source y and their weights: outputs 2y - 1 .. 2y + 2
// ascending, each tap that names y in tap order. Returns how many (at most 6).
int stinr_readers(int y, int n, out int o[6], out float wt[6]) {
  int c = 0;
  for (int Y = 2 * y - 1; Y <= 2 * y + 2; ++Y) {
    if (Y < 0 || Y >= 2 * n) continue;
    int s[2];
    float w[2];
    stinr_taps(Y, n, s, w);
    for (int a = 0; a < 2; ++a)
      if (s[a] == y) { o[c] = Y; wt[c] = w[a]; ++c; }
  }
  return c;
}
