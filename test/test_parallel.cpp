// util/parallel.h: a batch with several failures always reports the same one, the lowest.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>

#include "shapeprint/util/parallel.h"

using namespace shapeprint;

TEST(ParallelForFirstError, RethrowsTheLowestFailingItemWhateverTheThreadsDid) {
  for (int run = 0; run < 50; ++run) {
    std::atomic<int> done{0};
    try {
      parallel_for_first_error(200, [&](std::size_t i) {
        // The later failure usually finishes first.
        if (i == 37) std::this_thread::sleep_for(std::chrono::microseconds(200));
        if (i == 37 || i == 150) throw std::runtime_error("item " + std::to_string(i));
        ++done;
      });
      FAIL() << "no error";
    } catch (const std::runtime_error& e) {
      ASSERT_STREQ(e.what(), "item 37");
    }
    EXPECT_GE(done.load(), 37);  // every item below the failure ran
  }
}

TEST(ParallelForFirstError, RunsEveryItemWhenNoneFails) {
  std::vector<int> seen(1000, 0);
  parallel_for_first_error(seen.size(), [&](std::size_t i) { seen[i] += 1; });
  for (int s : seen) ASSERT_EQ(s, 1);
  parallel_for_first_error(0, [](std::size_t) { FAIL(); });
}
