#include "inr/encoding.hpp"

#include "inr/inr.hpp"

namespace stinr {
namespace {

class Frequency final : public Encoding {
 public:
  Frequency(Backend& be, uint32_t dims, uint32_t levels) : be_(be), dims_(dims), levels_(levels) {}
  uint32_t width() const override { return dims_ * (1 + 2 * levels_); }
  void forward(uint32_t n, const View& x, const View& out, float alpha) override {
    be_.encode({n, dims_, levels_, 0, alpha}, x, out);
  }
  void backward(uint32_t n, const View& x, const View& dout, const View* dx, float alpha) override {
    if (dx) be_.encode_backward({n, dims_, levels_, 0, alpha}, x, dout, *dx);
  }
  bool trained() const override { return false; }

 private:
  Backend& be_;
  uint32_t dims_, levels_;
};

class HashGrid final : public Encoding {
 public:
  HashGrid(Backend& be, const GridConfig& g, uint32_t dims, const ParamBuffers& store, size_t offset, const View& accum)
      : be_(be), g_(g), dims_(dims), store_(store), offset_(offset), accum_(accum) {}
  uint32_t width() const override { return uint32_t(g_.levels * g_.features); }
  void forward(uint32_t n, const View& x, const View& out, float alpha) override {
    be_.hash_encode(grid_params(g_, n, dims_, alpha), x, table(), out);
  }
  void backward(uint32_t n, const View& x, const View& dout, const View* dx, float alpha) override {
    const HashEncodeParams p = grid_params(g_, n, dims_, alpha);
    be_.hash_encode_backward(p, x, dout, accum_);
    if (dx) be_.hash_encode_backward_input(p, x, table(), dout, *dx);
  }
  bool trained() const override { return true; }

 private:
  // The table as the parameters are now (the store's buffer may be the parameter average).
  View table() const { return View(*store_.params, offset_, grid_params(g_, 1, dims_).params()); }
  Backend& be_;
  GridConfig g_;
  uint32_t dims_;
  const ParamBuffers& store_;
  size_t offset_;
  View accum_;
};

}  // namespace

std::unique_ptr<Encoding> frequency_encoding(Backend& be, uint32_t dims, uint32_t levels) {
  return std::make_unique<Frequency>(be, dims, levels);
}

std::unique_ptr<Encoding> grid_encoding(Backend& be, const GridConfig& g, uint32_t dims, const ParamBuffers& store,
                                        size_t offset, const View& accum) {
  return std::make_unique<HashGrid>(be, g, dims, store, offset, accum);
}

}  // namespace stinr
