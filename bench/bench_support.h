#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <type_traits>

namespace drillkit::bench {

struct Measurement {
  double wall_s = 0.0;
  double peak_mb = 0.0;
};

// Runs `work` in a forked child so that its peak resident set is its own: the child writes
// its wall time (or, when `work` returns a double, that: the seconds of the part it timed
// itself) to a pipe, the parent reads the child's peak from wait4. Aborts when the child
// fails.
template <typename F>
Measurement InChild(F&& work) {
  int fds[2];
  if (pipe(fds) != 0) std::abort();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const auto start = std::chrono::steady_clock::now();
    double wall = 0.0;
    if constexpr (std::is_same_v<std::invoke_result_t<F>, double>) {
      wall = work();
    } else {
      work();
      wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    if (write(fds[1], &wall, sizeof wall) != sizeof wall) _exit(2);
    _exit(0);
  }
  close(fds[1]);
  Measurement m;
  if (read(fds[0], &m.wall_s, sizeof m.wall_s) != sizeof m.wall_s) std::abort();
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) std::abort();
  m.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  return m;
}

}  // namespace drillkit::bench
