#pragma once
// A stack of planar float images: data[((f * channels + c) * height + y) * width + x].
// One type for PSFs (frames = 1), single captures and videos, so every loader, operator and
// writer agrees on one memory layout.
#include <cstddef>
#include <algorithm>
#include <string>
#include <vector>

namespace stinr {

struct Shape {
  int frames = 0, channels = 0, height = 0, width = 0;
  size_t plane() const { return size_t(height) * size_t(width); }
  size_t count() const { return size_t(frames) * size_t(channels) * plane(); }
  bool operator==(const Shape&) const = default;
  std::string str() const;  // "FxCxHxW"
};

struct Video {
  Shape shape;
  std::vector<float> data;
  // The stored value of full white when read from an integer file (255, 65535); 0 for float
  // data or data made in memory. to_unit() uses it to put pictures on [0, 1].
  float full_scale = 0;
  // A raw mosaic's colour filter pattern as its file states it (a DNG's CFAPattern: "rggb",
  // "bggr", "grbg", "gbrg"); "" when the file says none. io/dataset.cpp demosaics by it.
  std::string cfa;

  Video() = default;
  explicit Video(Shape s, float fill = 0.f) : shape(s), data(s.count(), fill) {}
  float* plane(int f, int c) { return data.data() + (size_t(f) * shape.channels + c) * shape.plane(); }
  const float* plane(int f, int c) const {
    return data.data() + (size_t(f) * shape.channels + c) * shape.plane();
  }
  float& at(int f, int c, int y, int x) { return plane(f, c)[size_t(y) * shape.width + x]; }
  float at(int f, int c, int y, int x) const { return plane(f, c)[size_t(y) * shape.width + x]; }
  // Frames [first, first + count) as a video of their own (a copy).
  Video frames(int first, int count) const {
    Video out(Shape{count, shape.channels, shape.height, shape.width});
    std::copy(plane(first, 0), plane(first, 0) + out.data.size(), out.data.begin());
    return out;
  }
};

// The largest value (0 for an empty or all-negative video): the usual display scale.
float max_value(const Video& v);

}  // namespace stinr
