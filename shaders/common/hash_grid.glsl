// The hash-grid encoding's arithmetic (HashEncodeParams in src/ops/encoding_params.hpp), written once
// for GLSL and C++ so that both faces round the same operations in the same order. Included by
// shaders/hash_*.comp and src/cpu_ref/hash_grid.cpp, which define STINR_PRECISE (GLSL:
// precise; C++: nothing, with -ffp-contract=off), STINR_OUT(T) (GLSL: out T; C++: T&) and
// STINR_INOUT(T) first, and in C++ make uint a 32-bit unsigned int and floor the float floor.
const uint STINR_HASH_P1 = 2654435761u;
const uint STINR_HASH_P2 = 805459861u;

// Cells a side of level l: base * growth^l, the power as l rounded products.
uint stinr_grid_res(uint base, float growth, uint l) {
  STINR_PRECISE float s = float(base);
  for (uint i = 0u; i < l; ++i) s = s * growth;
  return uint(floor(s));
}

// Entries of a level's table: min(T, (res + 1)^dims); dense when the grid fits.
uint stinr_grid_entries(uint res, uint dims, uint T, STINR_OUT(bool) dense) {
  uint e = 1u;
  dense = true;
  for (uint d = 0u; d < dims; ++d) {
    if (e > T / (res + 1u)) {
      dense = false;
      return T;
    }
    e = e * (res + 1u);
  }
  return e;
}

// The entry of level l's table (its first entry's index among all levels') and the level's
// geometry.
struct StinrLevel {
  uint res, entries, first;
  bool dense;
};
StinrLevel stinr_grid_level(uint base, float growth, uint log2_size, uint dims, uint l) {
  const uint T = 1u << log2_size;
  StinrLevel L;
  L.first = 0u;
  bool dense = true;
  for (uint k = 0u; k < l; ++k) L.first += stinr_grid_entries(stinr_grid_res(base, growth, k), dims, T, dense);
  L.res = stinr_grid_res(base, growth, l);
  L.entries = stinr_grid_entries(L.res, dims, T, dense);
  L.dense = dense;
  return L;
}

// One coordinate's cell and fraction on a level; inside = the coordinate is in [-1, 1] (the
// clamp passes no gradient outside).
void stinr_grid_cell(float p, uint res, STINR_OUT(uint) cell, STINR_OUT(float) frac, STINR_OUT(bool) inside) {
  STINR_PRECISE float a = p + 1.0f;
  a = a * 0.5f;
  inside = a >= 0.0f && a <= 1.0f;
  a = a >= 0.0f ? a : 0.0f;  // NaN goes to 0 too
  a = a <= 1.0f ? a : 1.0f;
  STINR_PRECISE float u = a * float(res);
  uint c = uint(floor(u));
  c = c < res ? c : res - 1u;
  cell = c;
  frac = u - float(c);
}

// Corner k's entry (bit d of k: the upper corner along d) for cells c0, c1, c2 (c2 unused in 2-D).
uint stinr_grid_index(StinrLevel L, uint dims, uint log2_size, uint c0, uint c1, uint c2, uint k) {
  const uint x0 = c0 + (k & 1u), x1 = c1 + ((k >> 1u) & 1u), x2 = c2 + ((k >> 2u) & 1u);
  if (L.dense) {
    const uint r = L.res + 1u;
    return dims == 3u ? x0 + r * (x1 + r * x2) : x0 + r * x1;
  }
  const uint h = dims == 3u ? (x0 ^ (x1 * STINR_HASH_P1) ^ (x2 * STINR_HASH_P2)) : (x0 ^ (x1 * STINR_HASH_P1));
  return h & ((1u << log2_size) - 1u);
}

// Corner k's weight: the product over d ascending of f_d (upper) or 1 - f_d (lower).
float stinr_grid_weight(uint dims, float f0, float f1, float f2, uint k) {
  STINR_PRECISE float w = (k & 1u) != 0u ? f0 : 1.0f - f0;
  STINR_PRECISE float w1 = ((k >> 1u) & 1u) != 0u ? f1 : 1.0f - f1;
  w = w * w1;
  if (dims == 3u) {
    STINR_PRECISE float w2 = ((k >> 2u) & 1u) != 0u ? f2 : 1.0f - f2;
    w = w * w2;
  }
  return w;
}

// dc_k/du_d: the weight's product with factor d replaced by +1 (upper) or -1 (lower), the
// others in ascending d.
float stinr_grid_dweight(uint dims, float f0, float f1, float f2, uint k, uint d) {
  STINR_PRECISE float w = 1.0f;
  for (uint e = 0u; e < dims; ++e) {
    const bool up = ((k >> e) & 1u) != 0u;
    const float f = e == 0u ? f0 : (e == 1u ? f1 : f2);
    STINR_PRECISE float t = e == d ? (up ? 1.0f : -1.0f) : (up ? f : 1.0f - f);
    w = w * t;
  }
  return w;
}

// The level weight of coarse to fine, as the sinusoidal encoding's.
float stinr_grid_level_weight(float alpha, uint l) {
  STINR_PRECISE float a = alpha - float(l);
  return a < 0.0f ? 0.0f : (a > 1.0f ? 1.0f : a);
}

// A contribution in fixed point (kHashFixedBits fractional bits): 64-bit two's complement as
// low and high words. The magnitude is split exactly in float (both parts are integers below
// 2^32 that a float holds), then negated in integers.
void stinr_fixed_split(float c, STINR_OUT(uint) lo, STINR_OUT(uint) hi) {
  STINR_PRECISE float s = c * 1099511627776.0f;  // 2^40, exact
  const bool neg = s < 0.0f;
  STINR_PRECISE float m = neg ? -s : s;
  m = m <= 2305843009213693952.0f ? m : 2305843009213693952.0f;  // 2^61; NaN to 0 below
  m = m >= 0.0f ? m : 0.0f;
  // To the nearest unit, ties away from zero (m + 0.5 is exact below 2^23; above, m is whole).
  m = m < 8388608.0f ? floor(m + 0.5f) : m;
  STINR_PRECISE float h = floor(m * 2.3283064365386963e-10f);  // 2^-32
  STINR_PRECISE float l = m - h * 4294967296.0f;
  uint ul = uint(l), uh = uint(h);
  if (neg) {
    ul = ~ul + 1u;
    uh = ~uh + (ul == 0u ? 1u : 0u);
  }
  lo = ul;
  hi = uh;
}

// The fixed-point value back as a float.
float stinr_fixed_value(uint lo, uint hi) {
  const bool neg = (hi & 0x80000000u) != 0u;
  uint ul = lo, uh = hi;
  if (neg) {
    ul = ~ul + 1u;
    uh = ~uh + (ul == 0u ? 1u : 0u);
  }
  STINR_PRECISE float m = float(uh) * 4294967296.0f + float(ul);
  m = m * 9.094947017729282e-13f;  // 2^-40
  return neg ? -m : m;
}
