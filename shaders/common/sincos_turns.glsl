// sin(2 pi u) and cos(2 pi u) for any float u, written once for GLSL and C++ so that the
// encoding is bit-identical on every backend (lavapipe's own sin drifts up to 23 ULP from
// glibc at |x| ~ 1e4). Included by shaders/encode*.comp and by src/cpu_ref/encode.cpp, which
// define STINR_PRECISE (GLSL: precise; C++: nothing, with -ffp-contract=off) and
// STINR_OUT(T) (GLSL: out T; C++: T&) first, and make floor() the float floor.
//
// The argument is in turns, so the range reduction is exact: r = u - floor(u) in [0, 1) and
// f = r - q/4 with q = floor(4 r + 1/2) are exact float operations (an integer and a quarter
// are subtracted from a value of the same binade), whatever the size of u. Callers get
// sin(2^k pi p) as stinr_sincos_turns(p * 2^(k-1)): multiplying by a power of two is exact
// too, so the highest frequencies lose nothing beyond the rounding of p itself. On
// f in [-1/8, 1/8] (angles up to pi/4) odd and even Taylor polynomials of degree 9 and 10 in
// f, coefficients (2 pi)^n / n! rounded to float, are within 2^-24 of the true values
// before their own rounding.
const float STINR_S1 = 6.2831854820251465f;
const float STINR_S3 = -41.34170150756836f;
const float STINR_S5 = 81.6052474975586f;
const float STINR_S7 = -76.70585632324219f;
const float STINR_S9 = 42.058692932128906f;
const float STINR_C2 = -19.739208221435547f;
const float STINR_C4 = 64.93939208984375f;
const float STINR_C6 = -85.45681762695312f;
const float STINR_C8 = 60.2446403503418f;
const float STINR_C10 = -26.42625617980957f;

void stinr_sincos_turns(float u, STINR_OUT(float) s, STINR_OUT(float) c) {
  STINR_PRECISE float r = u - floor(u);
  STINR_PRECISE float q = floor(4.0f * r + 0.5f);
  STINR_PRECISE float f = r - 0.25f * q;
  STINR_PRECISE float x2 = f * f;
  STINR_PRECISE float sp = f * (STINR_S1 + x2 * (STINR_S3 + x2 * (STINR_S5 + x2 * (STINR_S7 + x2 * STINR_S9))));
  STINR_PRECISE float cp = 1.0f + x2 * (STINR_C2 + x2 * (STINR_C4 + x2 * (STINR_C6 + x2 * (STINR_C8 + x2 * STINR_C10))));
  // The quadrant q mod 4 as selections, not branches (a vectorising compiler keeps them in
  // lanes): odd quadrants swap sine and cosine, quadrants 2 and 3 negate the sine, 1 and 2 the
  // cosine. Negation is exact.
  int quadrant = int(q) & 3;
  float a = (quadrant & 1) != 0 ? cp : sp;
  float b = (quadrant & 1) != 0 ? sp : cp;
  s = (quadrant & 2) != 0 ? -a : a;
  c = ((quadrant + 1) & 2) != 0 ? -b : b;
}
