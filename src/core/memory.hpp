#pragma once
// The memory this process may use: the least of the machine's physical
// memory, the cgroup limit (memory.max, v2; memory.limit_in_bytes, v1) and
// the address-space and data-segment limits (ulimit -v, -d).
#include <sys/resource.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cstdint>
#include <fstream>
#include <string>

namespace greenpack {

inline std::uint64_t memory_available() {
  std::uint64_t m = std::uint64_t(sysconf(_SC_PHYS_PAGES)) * std::uint64_t(sysconf(_SC_PAGESIZE));
  for (const char* f : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(f);
    std::string v;
    if (in >> v && !v.empty() && v.find_first_not_of("0123456789") == std::string::npos) {
      const std::uint64_t c = std::stoull(v);
      if (c > 0 && c < m) m = c;
    }
  }
  for (int r : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit l{};
    if (getrlimit(r, &l) == 0 && l.rlim_cur != RLIM_INFINITY && std::uint64_t(l.rlim_cur) < m) m = std::uint64_t(l.rlim_cur);
  }
  return m;
}

// Hands the heap memory freed so far back to the system. Between stages whose large objects were
// made by several threads (the engine's lists) and the next stage's arrays (which the allocator
// maps afresh), glibc keeps the freed heap: at N = 16 384 000 about 0.4 GB beside the field.
inline void return_freed_memory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace greenpack
