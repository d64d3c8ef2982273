#pragma once
// The machine's memory, for the memory budget checked before a run allocates (docs/robustness.md).
#include <cstdint>

namespace stinr {

// What can be allocated without swapping, in bytes: MemAvailable of /proc/meminfo, bounded by a
// cgroup v2 memory limit (a container) and by the address-space limit (ulimit -v) less what the
// process has mapped. 0 when unknown; at least 1 when a bound is known (nothing left: 1).
uint64_t available_host_memory_bytes();

}  // namespace stinr
