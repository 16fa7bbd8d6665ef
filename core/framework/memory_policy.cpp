#include "framework/memory_policy.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace orchard {

void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest on 64-bit systems
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace orchard
