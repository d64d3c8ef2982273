#pragma once
// A small persistent thread pool for the CPU backend. parallel_for splits [0, n) into
// contiguous chunks, one per worker; each index is processed by exactly one thread with the
// same per-element arithmetic as a serial loop, so results do not depend on the thread count.
#include <cstddef>
#include <functional>

namespace stinr {

// Number of worker threads: STINR_THREADS if set (1..256), else hardware concurrency.
int cpu_threads();
// Runs body(begin, end) over chunks of [0, n). Chunks of fewer than min_chunk indices are not
// split further. Blocks until all chunks are done; rethrows the first exception a chunk threw.
void parallel_for(size_t n, const std::function<void(size_t, size_t)>& body, size_t min_chunk = 1);

}  // namespace stinr
