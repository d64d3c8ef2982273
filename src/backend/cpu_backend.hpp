#pragma once
// The CPU backend: buffers are host vectors, each op runs cpu_ref::<op> at once.
#include "backend/backend.hpp"

namespace stinr {

std::unique_ptr<Backend> make_cpu_backend();

}  // namespace stinr
