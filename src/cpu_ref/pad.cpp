// Mirrors shaders/pad.comp.
#include <cstring>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void pad(const PadParams& p, const float* src, float* dst) {
  const size_t rows = size_t(p.planes) * p.dst_h;
  parallel_for(rows, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.dst_h, y = r % p.dst_h;
      float* d = dst + r * p.dst_stride;
      size_t copied = 0;
      if (y < p.src_h) {
        std::memcpy(d, src + (plane * p.src_h + y) * p.src_w, p.src_w * sizeof(float));
        copied = p.src_w;
      }
      std::memset(d + copied, 0, (p.dst_stride - copied) * sizeof(float));
    }
  }, 16);
}

}  // namespace stinr::cpu_ref
