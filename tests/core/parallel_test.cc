#include "core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace drillkit {
namespace {

// Every index once, whatever the count and the threads (0 and negative count as 1).
TEST(ForEachIndex, RunsEveryIndexOnceOnAnyNumberOfThreads) {
  for (const std::size_t count : {0, 1, 2, 7, 1000}) {
    for (const int threads : {-1, 0, 1, 2, 3, 8}) {
      std::vector<std::atomic<int>> runs(count);
      ForEachIndex(count, threads, [&](std::size_t i) { ++runs[i]; });
      for (std::size_t i = 0; i < count; ++i) {
        EXPECT_EQ(runs[i].load(), 1) << "index " << i << " of " << count << ", " << threads;
      }
    }
  }
}

// On two threads the pieces run at the same time: a, which waits for b, finishes only if b
// runs beside it. (The wait's 60 s bound only keeps a broken build from hanging the suite.)
TEST(RunBoth, RunsSideBySideOnTwoThreads) {
  std::mutex m;
  std::condition_variable cv;
  bool b_ran = false, a_saw_b = false;
  RunBoth(
      2,
      [&] {
        std::unique_lock<std::mutex> lock(m);
        a_saw_b = cv.wait_for(lock, std::chrono::seconds(60), [&] { return b_ran; });
      },
      [&] {
        {
          const std::lock_guard<std::mutex> lock(m);
          b_ran = true;
        }
        cv.notify_all();
      });
  EXPECT_TRUE(a_saw_b);
}

TEST(RunBoth, RunsAThenBOnOneThread) {
  std::vector<char> order;
  RunBoth(
      1, [&] { order.push_back('a'); }, [&] { order.push_back('b'); });
  EXPECT_EQ(order, (std::vector<char>{'a', 'b'}));
}

// A piece's exception reaches the caller once every thread has stopped: each piece that
// began has ended, and the first exception is the one rethrown.
TEST(ForEachIndex, RethrowsThePiecesExceptionAfterEveryThreadStopped) {
  for (const int threads : {1, 2, 4}) {
    std::atomic<int> begun{0}, ended{0};
    try {
      ForEachIndex(100, threads, [&](std::size_t i) {
        ++begun;
        if (i == 3) {
          ++ended;
          throw std::runtime_error("piece 3 failed");
        }
        ++ended;
      });
      ADD_FAILURE() << "no exception on " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "piece 3 failed");
    }
    EXPECT_EQ(begun.load(), ended.load()) << threads;
    EXPECT_GE(begun.load(), 4) << threads;  // indices 0-3 at least: 3 is taken after them
  }
}

}  // namespace
}  // namespace drillkit
