// Shared by shaders/batch_norm*.comp: one workgroup of 256 invocations per channel, which
// splits the channel's n values into 256 chunks of ceil(n / 256) (the last ones short or
// empty). A channel's sum is the chunks' sums in ascending order, each summed in ascending
// order; cpu_ref::batch_norm* (src/cpu_ref/udn_layers.cpp) uses the same chunks. No invocation
// loops over more than one chunk per pass (lavapipe ends an invocation's loops after 65535
// iterations in all: docs/kernels.md).
#define BN_CHUNKS 256u
shared float bn_part[BN_CHUNKS];
shared float bn_value[2];

// Invocation j's chunk [i0, i1) of a channel of n values.
void bn_chunk(uint j, uint n, out uint i0, out uint i1) {
  const uint len = (n + BN_CHUNKS - 1u) / BN_CHUNKS;
  i0 = min(j * len, n);
  i1 = min(i0 + len, n);
}

// The chunk sums in bn_part, added in ascending order by invocation 0; every invocation
// returns the total. Ends with a barrier, so bn_part may be refilled at once.
float bn_total(uint j, float mine, uint slot) {
  bn_part[j] = mine;
  barrier();
  if (j == 0u) {
    precise float s = 0.0;
    for (uint k = 0u; k < BN_CHUNKS; ++k) s = s + bn_part[k];
    bn_value[slot] = s;
  }
  barrier();
  return bn_value[slot];
}
