// The allocator policy of gsph's programs (called first in main). An engine allocates its per-pass
// arrays (pair caches, neighbour lists, the stability probe's evaluators) again and again; glibc
// hands blocks above its dynamic mmap threshold straight back to the kernel and trims the heap's
// top, so every new block of that size faulted its pages in again (a quarter of the 3-D strip's
// job start, docs/performance.md). Blocks up to 32 MiB now come from the heap, and up to 256 MiB of
// freed memory stays there for reuse instead of being returned at once.
#pragma once

namespace gsph {

void keepFreedMemoryForReuse();

}  // namespace gsph
