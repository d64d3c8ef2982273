#pragma once
// A backend that runs nothing and counts what its buffers would take: alloc returns a buffer
// without storage, uploads are dropped, downloads give zeros, ops only check their views. A
// model built on it reports the floats its parts allocate (live and at the peak), which is how
// a run's memory need is known before anything is allocated for real (inr_memory_bytes).
#include <memory>

#include "backend/backend.hpp"

namespace stinr {

class CountingBackend;
std::unique_ptr<CountingBackend> make_counting_backend();

class CountingBackend : public Backend {
 public:
  // Floats held by its live buffers now, and at most at once since it was made.
  virtual size_t live_floats() const = 0;
  virtual size_t peak_floats() const = 0;
};

}  // namespace stinr
