#include "core/cleanup.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <mutex>

#include "core/error.h"

namespace drillkit {
namespace {

constexpr int kSlots = 256;
constexpr std::size_t kPathBytes = 4096;

// Read by the signal handler without a lock: a slot's path is complete before its flag is
// set (release), and the handler reads the flag first (acquire).
std::array<std::array<char, kPathBytes>, kSlots> g_temporaries;
std::array<std::atomic<bool>, kSlots> g_temporary_used;
std::array<std::atomic<pid_t>, kSlots> g_children;
std::mutex g_registry;
// Threads between a fork and the child's registration: the handler waits for them, so that
// no child it does not know of is left to create a file after the sweep below.
std::atomic<int> g_forking{0};

// Children are stopped and reaped before the temporaries are removed: a child (gnuplot, a
// batch step) opens its output files itself, and would otherwise create one after its
// removal.
void OnStopSignal(int signal_number) {
  for (int spins = 0; spins < 1000 && g_forking.load(std::memory_order_acquire) > 0; ++spins) {
    const timespec pause{0, 1000000};
    ::nanosleep(&pause, nullptr);
  }
  for (auto& child : g_children) {
    const pid_t pid = child.load(std::memory_order_acquire);
    if (pid > 0) ::kill(pid, SIGTERM);
  }
  for (auto& child : g_children) {
    const pid_t pid = child.load(std::memory_order_acquire);
    if (pid <= 0) continue;
    while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  for (int i = 0; i < kSlots; ++i) {
    if (g_temporary_used[static_cast<std::size_t>(i)].load(std::memory_order_acquire)) {
      ::unlink(g_temporaries[static_cast<std::size_t>(i)].data());
    }
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

sigset_t StopSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&signals, signal_number);
  return signals;
}

bool ProcessAlive(pid_t pid) {
  return ::kill(pid, 0) == 0 || errno != ESRCH;
}

}  // namespace

void InstallCleanupHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    ::sigaction(signal_number, &action, nullptr);
  }
}

std::filesystem::path TemporaryFor(const std::filesystem::path& target) {
  const std::filesystem::path folder =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  return folder / ("." + target.filename().string() + ".tmp." +
                   std::to_string(static_cast<long>(::getpid())));
}

int RegisterTemporary(const std::string& path) {
  if (path.size() >= kPathBytes) {
    throw InputError(path, "file name", "expected a path shorter than 4096 bytes");
  }
  const std::lock_guard<std::mutex> lock(g_registry);
  for (int i = 0; i < kSlots; ++i) {
    auto& used = g_temporary_used[static_cast<std::size_t>(i)];
    if (used.load(std::memory_order_relaxed)) continue;
    std::memcpy(g_temporaries[static_cast<std::size_t>(i)].data(), path.c_str(), path.size() + 1);
    used.store(true, std::memory_order_release);
    return i;
  }
  throw Error("more than 256 temporary outputs at once");
}

void ReleaseTemporary(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  g_temporary_used[static_cast<std::size_t>(slot)].store(false, std::memory_order_release);
}

ScratchFile::ScratchFile(const std::string& target)
    : path_(TemporaryFor(target).string()), slot_(RegisterTemporary(path_)) {}

ScratchFile::~ScratchFile() {
  ::unlink(path_.c_str());
  ReleaseTemporary(slot_);
}

void RegisterChild(pid_t pid) {
  const std::lock_guard<std::mutex> lock(g_registry);
  for (auto& child : g_children) {
    pid_t empty = 0;
    if (child.compare_exchange_strong(empty, pid)) return;
  }
}

void ReleaseChild(pid_t pid) {
  const std::lock_guard<std::mutex> lock(g_registry);
  for (auto& child : g_children) {
    pid_t expected = pid;
    if (child.compare_exchange_strong(expected, 0)) return;
  }
}

void SweepStaleTemporaries(const std::filesystem::path& folder) {
  std::error_code error;
  for (std::filesystem::directory_iterator it(folder.empty() ? "." : folder, error), end;
       !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name.front() != '.') continue;
    const auto marker = name.rfind(".tmp.");
    if (marker == std::string::npos) continue;
    const std::string digits = name.substr(marker + 5);
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
      continue;
    }
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid() || ProcessAlive(pid)) continue;
    std::error_code ignored;
    std::filesystem::remove(it->path(), ignored);
  }
}

pid_t StartChildProcess(const std::vector<std::string>& argv,
                        const std::string& stdin_path,
                        const std::string& stdout_path,
                        const std::string& stderr_path,
                        const std::vector<InheritedFd>& inherited) {
  if (inherited.size() > kMaxInheritedFds) return -1;
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  // Until the child is registered, this thread holds the stop signals and the handler (in
  // another thread) waits on g_forking. Should this process be killed outright, the child
  // dies with it (PR_SET_PDEATHSIG).
  const sigset_t stop_signals = StopSignals();
  sigset_t previous_mask;
  ::pthread_sigmask(SIG_BLOCK, &stop_signals, &previous_mask);
  g_forking.fetch_add(1, std::memory_order_acq_rel);
  const pid_t pid = ::fork();
  if (pid < 0) {
    g_forking.fetch_sub(1, std::memory_order_acq_rel);
    ::pthread_sigmask(SIG_SETMASK, &previous_mask, nullptr);
    return -1;
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(128 + SIGTERM);
    for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) ::signal(signal_number, SIG_DFL);
    ::pthread_sigmask(SIG_SETMASK, &previous_mask, nullptr);
    const auto redirect = [](const std::string& path, int fd, int flags) {
      if (path.empty()) return;
      const int opened = ::open(path.c_str(), flags, 0644);
      if (opened < 0) ::_exit(127);
      ::dup2(opened, fd);
      ::close(opened);
    };
    if (stdin_path.empty()) {
      redirect("/dev/null", 0, O_RDONLY);
    } else {
      redirect(stdin_path, 0, O_RDONLY);
    }
    redirect(stdout_path, 1, O_WRONLY | O_CREAT | O_TRUNC);
    if (!stderr_path.empty() && stderr_path == stdout_path) {
      ::dup2(1, 2);
    } else {
      redirect(stderr_path, 2, O_WRONLY | O_CREAT | O_TRUNC);
    }
    // Each inherited descriptor first to a free one above them all, so that none lands on
    // another before it has moved, then to its place (dup2 clears close-on-exec). No
    // allocation here: another thread may have held malloc's lock at the fork.
    std::array<int, kMaxInheritedFds> moved{};
    for (std::size_t i = 0; i < inherited.size(); ++i)
      moved[i] = ::fcntl(inherited[i].fd, F_DUPFD, 64);
    for (std::size_t i = 0; i < inherited.size(); ++i) {
      if (moved[i] < 0 || ::dup2(moved[i], inherited[i].child_fd) < 0) ::_exit(127);
      ::close(moved[i]);
    }
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  RegisterChild(pid);
  g_forking.fetch_sub(1, std::memory_order_acq_rel);
  ::pthread_sigmask(SIG_SETMASK, &previous_mask, nullptr);
  return pid;
}

int WaitChildProcess(pid_t pid) {
  int status = 0;
  pid_t ended = 0;
  while ((ended = ::waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  ReleaseChild(pid);
  // Reaped already, by the stop signal's handler, which ended it with SIGTERM: whatever it
  // was doing did not finish, and status holds nothing of it.
  if (ended != pid) return 128 + SIGTERM;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 127;
}

int RunChildProcess(const std::vector<std::string>& argv,
                    const std::string& stdin_path,
                    const std::string& stdout_path,
                    const std::string& stderr_path) {
  const pid_t pid = StartChildProcess(argv, stdin_path, stdout_path, stderr_path, {});
  return pid < 0 ? 127 : WaitChildProcess(pid);
}

}  // namespace drillkit
