// The GLIBC_TUNABLES that gsph's programs set for transparent huge pages (memory_policy.hpp): the
// tunable added to what is there, never a second time, and a user's own setting of it kept.
#include <gtest/gtest.h>

#include "gsph/memory_policy.hpp"

namespace gsph {
namespace {

TEST(MemoryPolicy, HugePagesTunableIsAddedOnceAndAUsersChoiceKept) {
  EXPECT_EQ(tunablesWithHugePages(nullptr), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunablesWithHugePages(""), "glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunablesWithHugePages("glibc.malloc.check=3"), "glibc.malloc.check=3:glibc.malloc.hugetlb=1");
  EXPECT_EQ(tunablesWithHugePages("glibc.malloc.hugetlb=1"), std::nullopt);  // after the re-execution
  EXPECT_EQ(tunablesWithHugePages("glibc.malloc.hugetlb=0"), std::nullopt);  // opted out
  EXPECT_EQ(tunablesWithHugePages("glibc.malloc.check=3:glibc.malloc.hugetlb=2"), std::nullopt);
}

}  // namespace
}  // namespace gsph
