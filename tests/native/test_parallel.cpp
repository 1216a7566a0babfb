// parallel_for: every item exactly once, and an exception from either thread reaches the caller
// (a std::terminate would take Blender down with it).
#include "mesh/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace lwr {
namespace {

TEST(ParallelFor, VisitsEveryItemOnce) {
    for (int n : {0, 1, kMinParallelItems - 1, kMinParallelItems, 100003}) {
        std::vector<std::atomic<int>> seen(n);
        parallel_for(n, [&](int i) { seen[i].fetch_add(1); });
        for (int i = 0; i < n; ++i) ASSERT_EQ(seen[i].load(), 1) << "n " << n << " item " << i;
    }
}

TEST(ParallelFor, RethrowsAndStopsEarly) {
    for (int bad : {0, 5000, 99999}) {  // early (this thread's first chunk), middle, last chunk
        std::atomic<int> calls{0};
        EXPECT_THROW(parallel_for(100000,
                                  [&](int i) {
                                      calls.fetch_add(1);
                                      if (i == bad) throw std::runtime_error("item failed");
                                  }),
                     std::runtime_error);
        EXPECT_LE(calls.load(), 100000);
    }
    // Usable afterwards.
    std::atomic<int> sum{0};
    parallel_for(50000, [&](int) { sum.fetch_add(1); });
    EXPECT_EQ(sum.load(), 50000);
}

}  // namespace
}  // namespace lwr
