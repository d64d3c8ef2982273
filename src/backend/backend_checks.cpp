// The view checks of every backend op, generated from the op list (ops/op_params.hpp): each
// view lies inside its buffer and holds the float slots its row gives, after the op's shape
// rule (below, named in its row) holds, so a bad call throws BadInput the same way on every
// backend (the Vulkan backend used to bind whatever it was given and read past the buffer).
#include <array>
#include <functional>
#include <string>

#include "backend/backend.hpp"
#include "core/error.hpp"

namespace stinr {
namespace {

// The view of buffer `buf` of op `op` lies inside its buffer and holds at least n floats. The
// message is built only when it fails (this runs on every op call).
void need(const View& v, size_t n, const char* op, const std::string& buf) {
  auto what = [&] { return std::string(op) + " " + buf; };
  if (!v.buf) bad_input(what() + ": no buffer");
  if (v.offset > v.buf->size() || v.count > v.buf->size() - v.offset)
    bad_input(what() + ": view [" + std::to_string(v.offset) + ", " + std::to_string(v.offset + v.count) +
              ") lies outside its buffer of " + std::to_string(v.buf->size()) + " floats");
  if (v.count < n) bad_input(what() + " view holds " + std::to_string(v.count) + " floats, op needs " + std::to_string(n));
}

// The op's buffer names, from its row's "(a, b, c)".
template <size_t N>
std::array<std::string, N> buffer_names(const char* list) {
  std::array<std::string, N> names;
  size_t k = 0;
  for (const char* c = list; *c && k < N; ++c) {
    if (*c == ',') ++k;
    else if (*c != '(' && *c != ')' && *c != ' ') names[k] += *c;
  }
  return names;
}

// The shape rules of the op list: what an op's parameters must meet beyond its views' sizes.
// `any`: no rule.
template <class P>
void any(const P&, const char*) {}

// A half output is written two elements a word: its rows start at even elements and hold an
// even number of them, so no word is shared with another row or with the caller's padding.
void half_out_rows(const MlpParams& p, const char* op) {
  if ((p.half & kHalfOut) && (p.out_stride % 2 != 0 || p.out_dim % 2 != 0))
    bad_input(std::string(op) + ": fp16 output rows need an even width and stride (got " + std::to_string(p.out_dim) +
              " and " + std::to_string(p.out_stride) + ")");
}

void fp32_out(const MlpParams& p, const char* op) {
  if (p.half & kHalfOut) bad_input(std::string(op) + ": its output (a gradient) is fp32");
}

void half_in_only(const MlpGradParams& p, const char* op) {
  if (p.half & ~kHalfIn) bad_input(std::string(op) + ": only its input activations can be fp16");
}

// The fused kernels keep a layer in registers: the same contract on every backend.
void fused_fits(const MlpFusedParams& p, const char* op) {
  if (p.half && p.width % 2 != 0)
    bad_input(std::string(op) + ": fp16 hidden layers need an even width (got " + std::to_string(p.width) + ")");
  if (!p.fits())
    bad_input(std::string(op) + ": needs depth >= 1 and layers 1 to " + std::to_string(kMlpFusedMaxWidth) + " wide");
}

void frames_fit(const MlpFusedGradParams& p, const char* op) {
  fused_fits(p.net, op);
  if (p.frames < 1 || p.net.n % p.frames != 0)
    bad_input(std::string(op) + ": " + std::to_string(p.net.n) + " points are not " + std::to_string(p.frames) +
              " frames of equal size");
}

void some_parts(const SumPartialsParams& p, const char* op) {
  if (p.parts == 0) bad_input(std::string(op) + ": no partial sums (parts = 0)");
}

// The convolution's shape: what its reflection padding and index arithmetic hold.
void conv_shape(const Conv2dParams& p, const char* op) {
  if ((p.k != 1 && p.k != 3) || (p.stride != 1 && p.stride != 2) || p.cin < 1 || p.cout < 1 || p.h < 1 || p.w < 1)
    bad_input(std::string(op) + ": needs a 1x1 or 3x3 kernel, stride 1 or 2 and at least one channel and pixel");
  if (p.k == 3 && (p.h < 2 || p.w < 2))
    bad_input(std::string(op) + ": reflection padding needs planes of at least 2x2 (got " + std::to_string(p.h) + "x" +
              std::to_string(p.w) + ")");
  if (p.weights() >= (size_t(1) << 31) || p.in_size() >= (size_t(1) << 31) || size_t(p.cout) * p.h * p.w >= (size_t(1) << 31))
    bad_input(std::string(op) + ": too large for 32-bit indices");
}

void norm_backward_shape(const BatchNormParams& p, const char* op) {
  if (p.n == 0) bad_input(std::string(op) + ": a channel needs at least one value");
  if (p.size() >= (size_t(1) << 31)) bad_input(std::string(op) + ": too large for 32-bit indices");
}

void norm_shape(const BatchNormParams& p, const char* op) {
  norm_backward_shape(p, op);
  if (!(p.eps > 0)) bad_input(std::string(op) + ": eps must be positive");
}

void upsample_shape(const UpsampleParams& p, const char* op) {
  if (p.out_size() >= (size_t(1) << 31)) bad_input(std::string(op) + ": too large for 32-bit indices");
}

void tv_shape(const TvGradParams& p, const char* op) {
  if (p.width == 0 || p.height == 0 || p.planes == 0) bad_input(std::string(op) + ": empty planes");
}

void motion_tv_shape(const MotionTvGradParams& p, const char* op) {
  if (p.points == 0 || p.frames == 0) bad_input(std::string(op) + ": no points");
}

void hash_shape(const HashEncodeParams& p, const char*) { check_hash_encode_shape(p); }

void fgp_st_shape(const FgpStDualParams& p, const char* op) {
  if (p.projection > kFgpAnisotropicTime) bad_input(std::string(op) + ": projection must be 0, 1 or 2");
  if (p.projection == kFgpIsotropic && p.step != p.step_t) bad_input(std::string(op) + ": the isotropic projection takes one step");
}

}  // namespace

// The hash grid's shape: what its kernels' index arithmetic (32-bit) holds.
void check_hash_encode_shape(const HashEncodeParams& p) {
  if ((p.dims != 2 && p.dims != 3) || p.levels < 1 || p.levels > 32 || p.features < 1 || p.features > 8 ||
      p.log2_size < 1 || p.log2_size > 24 || p.base < 1 || !(p.growth >= 1 && p.growth <= 16))
    bad_input("hash_encode: needs 2 or 3 dims, 1-32 levels, 1-8 features, a table of 2^1 to 2^24 entries, a base "
              "resolution >= 1 and a growth in [1, 16]");
  if (p.resolution(p.levels - 1) >= (1u << 24) || 2 * p.params() >= (size_t(1) << 32))
    bad_input("hash_encode: the finest level or the table is too large for 32-bit indices");
  if (p.stride != 0 && p.stride < p.width()) bad_input("hash_encode: rows narrower than the encoding");
}

// check_<op>: its shape rule, then each view against its row's size, in the buffers' order.
#define STINR_VIEW_CHECK(name, P, decl, args, grid, sizes, rule)                                  \
  void check_##name(const P& p, STINR_UNPAREN decl) {                                            \
    rule(p, #name);                                                                              \
    const std::reference_wrapper<const View> views[] = {STINR_UNPAREN args};                     \
    const size_t need_floats[] = {STINR_UNPAREN sizes};                                          \
    constexpr size_t n = sizeof(views) / sizeof(views[0]);                                       \
    static_assert(n == sizeof(need_floats) / sizeof(need_floats[0]), #name ": a size per buffer"); \
    static const std::array<std::string, n> names = buffer_names<n>(#args);                      \
    for (size_t i = 0; i < n; ++i) need(views[i], need_floats[i], #name, names[i]);                \
  }
STINR_BACKEND_OPS(STINR_VIEW_CHECK)
#undef STINR_VIEW_CHECK

}  // namespace stinr
