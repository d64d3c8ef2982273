#include "core/memory.hpp"

#include "core/threads.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace stinr {
namespace {

// The first number after `key` in a "key value" text file (0 when absent).
uint64_t read_field(const char* path, const char* key, uint64_t scale) {
  FILE* f = std::fopen(path, "r");
  if (!f) return 0;
  char line[256];
  unsigned long long v = 0;
  const size_t n = std::strlen(key);
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, key, n) == 0 && std::sscanf(line + n, " %llu", &v) == 1) break;
  std::fclose(f);
  return uint64_t(v) * scale;
}

// A single-number file such as cgroup v2's memory.max ("max" or a count of bytes; 0 when absent
// or unlimited).
uint64_t read_number(const char* path) {
  FILE* f = std::fopen(path, "r");
  if (!f) return 0;
  unsigned long long v = 0;
  const int got = std::fscanf(f, "%llu", &v);
  std::fclose(f);
  return got == 1 ? uint64_t(v) : 0;
}

}  // namespace

uint64_t available_host_memory_bytes() {
  uint64_t have = read_field("/proc/meminfo", "MemAvailable:", 1024);
  // A bound of nothing left is 1 byte, not 0 (which says "unknown" and would skip the checks).
  auto bound = [&](uint64_t b) {
    b = std::max<uint64_t>(b, 1);
    have = have > 0 ? std::min(have, b) : b;
  };
  // A container's limit (cgroup v2), which MemAvailable does not show.
  if (const uint64_t max = read_number("/sys/fs/cgroup/memory.max"); max > 0) {
    const uint64_t used = read_number("/sys/fs/cgroup/memory.current");
    bound(max > used ? max - used : 0);
  }
  // The address-space limit (ulimit -v) less what the process has mapped already and what the
  // worker threads' malloc arenas will map once they allocate (glibc reserves 64 MiB of address
  // space per arena; resident only as used, so this counts against ulimit -v alone).
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
    const uint64_t mapped = read_field("/proc/self/status", "VmSize:", 1024) + uint64_t(cpu_threads()) * (64ull << 20);
    bound(uint64_t(as.rlim_cur) > mapped ? uint64_t(as.rlim_cur) - mapped : 0);
  }
  return have;
}

}  // namespace stinr
