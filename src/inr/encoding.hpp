#pragma once
// The INR's spatial encodings as parts with one interface: the sinusoidal (frequency) encoding
// of EncodeParams and the multiresolution hash grid of HashEncodeParams (its table in the shared
// parameter store, its gradient into a fixed-point accumulator). A new encoding joins by
// implementing Encoding. Coarse to fine is a schedule of its own (CoarseToFine): the level
// weight alpha each pass is given.
#include <cstdint>
#include <memory>

#include "backend/backend.hpp"
#include "inr/mlp.hpp"

namespace stinr {

struct GridConfig;

class Encoding {
 public:
  virtual ~Encoding() = default;
  virtual uint32_t width() const = 0;  // floats out per point
  // out (n rows of width()) from n points x (dims floats each), levels weighed by alpha.
  virtual void forward(uint32_t n, const View& x, const View& out, float alpha) = 0;
  // From dL/d(out): the encoding's own parameters' gradient (a hash grid's table, accumulated),
  // then dL/dx when dx is given.
  virtual void backward(uint32_t n, const View& x, const View& dout, const View* dx, float alpha) = 0;
  virtual bool trained() const = 0;  // has parameters of its own (so needs dL/d(out) even for a fixed x)
};

// gamma(x): for each of `dims` coordinates, x, then sin and cos at `levels` octaves (EncodeParams).
std::unique_ptr<Encoding> frequency_encoding(Backend& be, uint32_t dims, uint32_t levels);
// The hash grid g of `dims` coordinates; its table at `offset` of store.params, its gradient
// accumulated into `accum` (2 words a parameter, finalized by the caller: hash_grad_finalize).
std::unique_ptr<Encoding> grid_encoding(Backend& be, const GridConfig& g, uint32_t dims, const ParamBuffers& store,
                                        size_t offset, const View& accum);

// Coarse to fine: over the first `fraction` of `iterations` steps, the levels switch on one by
// one (alpha from 0 to `levels`); after it, and when fraction is 0, every level at full weight.
struct CoarseToFine {
  float fraction = 0;
  int iterations = 0, levels = 0;
  float alpha(int k) const {
    if (!(fraction > 0) || iterations < 1) return 1e30f;
    const double ramp = double(fraction) * iterations;
    if (k >= ramp) return 1e30f;  // every level at full weight: the plain encoding
    return float(double(levels) * double(k) / ramp);
  }
};

}  // namespace stinr
