#pragma once
// Parameters of each op, shared by cpu_ref and the Vulkan host code. The layouts of the
// *Params structs that shaders read as push constants are mirrored in shaders/common/*.glsl:
// keep both in step (static_asserts below pin the sizes).
#include <cstdint>

namespace stinr {

// Packed layout of a batched real 2-D FFT of nx x ny (x fastest), in place: each real row
// holds nx values followed by padding to row_stride() = 2 * (nx / 2 + 1) floats, so the same
// storage holds the half spectrum of ny rows of (nx / 2 + 1) complex values (re, im).
//
// The data window (data_h x data_w at the top left of each plane; 0 = the whole plane): the
// input of a forward transform is zero outside it, which the caller guarantees, and after an
// inverse only the window is valid. Backends use it to skip work on the zero padding (VkFFT's
// performZeropadding, row skipping on the CPU).
struct FftShape {
  int nx = 0, ny = 0, batches = 0;
  int data_h = 0, data_w = 0;
  int window_h() const { return data_h > 0 && data_h < ny ? data_h : ny; }
  int window_w() const { return data_w > 0 && data_w < nx ? data_w : nx; }
  int half() const { return nx / 2 + 1; }
  int row_stride() const { return 2 * half(); }
  size_t plane_floats() const { return size_t(row_stride()) * size_t(ny); }
  size_t floats() const { return plane_floats() * size_t(batches); }
  bool operator==(const FftShape&) const = default;
};

// pad: dst[p][y][x] = src[p][y][x] for y < src_h, x < src_w; 0 elsewhere, for every
// y < dst_h, x < dst_stride (the R2C padding columns too). Planes p < planes.
struct PadParams {
  uint32_t planes, src_h, src_w, dst_h, dst_stride;
};

// crop: dst[p][y][x] = src[p][y][x] for y < h, x < w; dst is dense (h x w per plane), src
// has src_h rows of src_stride floats per plane. The adjoint of pad, and pad's left inverse.
struct CropParams {
  uint32_t planes, h, w, src_h, src_stride;
};

// cmul: in place, spec[p][k] = spec[p][k] * K[p % kernel_planes][k] (conjugate of K when
// conjugate != 0), complex interleaved; each plane holds `rows` rows of `row` complex values.
// The adjoint of a convolution is the same product with conj(K).
struct CmulParams {
  uint32_t planes, kernel_planes, row, rows, conjugate;
  uint64_t plane_complex() const { return uint64_t(row) * rows; }
};

// axpby: y[i] = a * x[i] + b * y[i], i < n.
struct AxpbyParams {
  uint32_t n;
  float a, b;
};

static_assert(sizeof(PadParams) == 20 && sizeof(CropParams) == 20 && sizeof(CmulParams) == 20 &&
              sizeof(AxpbyParams) == 12, "push-constant layouts are mirrored in shaders/");

}  // namespace stinr
