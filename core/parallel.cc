#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace drillkit {

void ForEachIndex(std::size_t count, int threads, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto run = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        work(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = count;
      }
    }
  };
  const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(std::max(threads, 1)),
                                                    std::max<std::size_t>(count, 1));
  std::vector<std::thread> pool;
  pool.reserve(workers);
  try {
    for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(run);
  } catch (const std::system_error&) {
    // No thread to be had: the ones there are (this one at least) do the work.
  }
  run();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

void RunBoth(int threads, const std::function<void()>& a, const std::function<void()>& b) {
  ForEachIndex(2, threads, [&](std::size_t i) { i == 0 ? a() : b(); });
}

}  // namespace drillkit
