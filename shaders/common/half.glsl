// Half-precision storage (the layout of src/ops/op_params.hpp, "Half-precision storage"), read
// and written through uint words: element e of a half tensor whose view starts at float slot
// `base` is the low (e even) or high (e odd) half of word base + e / 2. The conversions are
// integer arithmetic, the same as src/cpu_ref/half.hpp, so the bits are the same on every device
// (packHalf2x16 may round toward zero on a GPU, unpackHalf2x16 may flush subnormal halves).
// Narrowing: saturate at +-65504, then round to nearest even, subnormals kept, NaN quiet.
const float STINR_HALF_MAX = 65504.0;

uint stinr_half_bits(float v) {
  const float c = v > STINR_HALF_MAX ? STINR_HALF_MAX : (v < -STINR_HALF_MAX ? -STINR_HALF_MAX : v);
  const uint x = floatBitsToUint(c), sign = (x >> 16) & 0x8000u, ax = x & 0x7FFFFFFFu;
  if (ax > 0x7F800000u) return sign | 0x7E00u | ((ax >> 13) & 0x3FFu);
  if (ax >= 0x38800000u) {
    const uint h = (ax - 0x38000000u) >> 13, rem = ax & 0x1FFFu;
    return sign | (h + ((rem > 0x1000u || (rem == 0x1000u && (h & 1u) != 0u)) ? 1u : 0u));
  }
  const uint e = ax >> 23;
  if (e < 102u) return sign;
  const uint m = (ax & 0x7FFFFFu) | 0x800000u, shift = 126u - e, h = m >> shift;
  const uint rem = m & ((1u << shift) - 1u), halfway = 1u << (shift - 1u);
  return sign | (h + ((rem > halfway || (rem == halfway && (h & 1u) != 0u)) ? 1u : 0u));
}

float stinr_half_value(uint u) {
  const uint sign = (u & 0x8000u) << 16, e = (u >> 10) & 0x1Fu, m = u & 0x3FFu;
  if (e == 0u) return uintBitsToFloat(floatBitsToUint(float(m) * 5.9604644775390625e-8) | sign);
  return uintBitsToFloat(sign | (e == 31u ? 0x7F800000u : (e + 112u) << 23) | (m << 13));
}

// Element e's half in its word, widened.
float stinr_half_word(uint word, uint e) { return stinr_half_value((e & 1u) != 0u ? word >> 16 : word & 0xFFFFu); }

uint stinr_pack2(float lo, float hi) { return stinr_half_bits(lo) | (stinr_half_bits(hi) << 16); }

// The MLP shaders' fp16 flags (MlpParams::half, MlpFusedParams::half; their push constants carry
// the same value as hflags) as the pipeline's specialisation constant 0, one pipeline per value
// (src/host/pipelines.hpp): the driver folds every test of it, so the fp32 pipelines carry no
// fp16 code. A shader that never reads it is unaffected.
layout(constant_id = 0) const uint HFLAGS = 0u;

// Element e of a view that starts at word `base` of buffer `buf`: fp32, or packed halves when
// `halves`. The one fp32-or-half load of the MLP shaders.
#define STINR_LOAD(buf, base, e, halves) ((halves) ? stinr_half_word(buf[(base) + (e) / 2u], (e)) : uintBitsToFloat(buf[(base) + (e)]))

// Float slots of a hidden layer's region of n x width values (packed when `halves`; width even).
uint stinr_region_slots(uint n, uint width, bool halves) { return halves ? n * width / 2u : n * width; }
