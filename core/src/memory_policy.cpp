#include "gsph/memory_policy.hpp"

#include <malloc.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace gsph {

void keepFreedMemoryForReuse() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest allowed value on 64-bit
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

std::optional<std::string> tunablesWithHugePages(const char* given) {
  constexpr const char* kHugePages = "glibc.malloc.hugetlb=1";
  const std::string tunables = given ? given : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return std::nullopt;
  return tunables.empty() ? std::string(kHugePages) : tunables + ":" + kHugePages;
}

void useTransparentHugePages(char** argv) {
  const std::optional<std::string> tunables = tunablesWithHugePages(std::getenv("GLIBC_TUNABLES"));
  if (!tunables || setenv("GLIBC_TUNABLES", tunables->c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only if it failed
}

}  // namespace gsph
