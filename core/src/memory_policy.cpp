#include "gsph/memory_policy.hpp"

#include <malloc.h>

namespace gsph {

void keepFreedMemoryForReuse() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest allowed value on 64-bit
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace gsph
