// Mirrors shaders/crop.comp.
#include <cstring>

#include "core/threads.hpp"
#include "cpu_ref/ops.hpp"

namespace stinr::cpu_ref {

void crop(const CropParams& p, const float* src, float* dst) {
  const size_t rows = size_t(p.planes) * p.h;
  parallel_for(rows, [&](size_t r0, size_t r1) {
    for (size_t r = r0; r < r1; ++r) {
      const size_t plane = r / p.h, y = r % p.h;
      std::memcpy(dst + r * p.w, src + (plane * p.src_h + y) * p.src_stride, p.w * sizeof(float));
    }
  }, 16);
}

}  // namespace stinr::cpu_ref
