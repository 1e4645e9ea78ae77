// The allocator policy of gsph's programs (called first in main). An engine allocates its per-pass
// arrays (pair caches, neighbour lists, the stability probe's evaluators) again and again; glibc
// hands blocks above its dynamic mmap threshold straight back to the kernel and trims the heap's
// top, so every new block of that size faulted its pages in again (a quarter of the 3-D strip's
// job start, docs/performance.md). Blocks up to 32 MiB now come from the heap, and up to 256 MiB of
// freed memory stays there for reuse instead of being returned at once.
#pragma once
#include <optional>
#include <string>

namespace gsph {

void keepFreedMemoryForReuse();

// Transparent huge pages for what malloc maps: glibc's tunable glibc.malloc.hugetlb=1 (glibc 2.35
// and later) has malloc advise the kernel (MADV_HUGEPAGE) on the memory it takes, so the arrays of
// a large run fault in 2 MiB at a time instead of 4 KiB (docs/performance.md, "Huge pages").
// Tunables are read when a process starts: a program started without it sets it in its
// environment and executes itself again with the same arguments, before anything else has run.
// A GLIBC_TUNABLES that already names glibc.malloc.hugetlb (=0 to opt out) is left as it is; where
// the program cannot execute itself (no /proc) it goes on with the pages it has.
void useTransparentHugePages(char** argv);

// The GLIBC_TUNABLES that useTransparentHugePages sets, given the current one (null: unset), or
// nothing where the current one already names glibc.malloc.hugetlb.
std::optional<std::string> tunablesWithHugePages(const char* given);

}  // namespace gsph
