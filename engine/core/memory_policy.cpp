#include "engine/core/memory_policy.hpp"

#include <malloc.h>

namespace drift {

void keep_freed_memory_for_reuse() {
  // 32 MB is the most glibc takes for the mapping threshold on 64-bit; setting it also stops
  // glibc moving it (and the trim threshold) by itself.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace drift
