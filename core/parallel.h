#pragma once

#include <cstddef>
#include <functional>

namespace drillkit {

// Independent pieces of work on more than one thread. The pieces must not depend on which
// thread runs them or in what order, so that the results are the same on any number.

// Calls work(i) once for every i in [0, count), on up to `threads` threads (this one among
// them; fewer than 1 counts as 1), each taking the next index when it is free. When a piece
// throws, no further index is begun, and once every thread has stopped the first exception
// is rethrown here.
void ForEachIndex(std::size_t count, int threads, const std::function<void(std::size_t)>& work);

// Runs a and b: side by side when `threads` > 1, else a then b.
void RunBoth(int threads, const std::function<void()>& a, const std::function<void()>& b);

}  // namespace drillkit
