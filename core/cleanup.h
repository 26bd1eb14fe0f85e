#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace drillkit {

// What a command leaves behind when it is stopped part way. Temporary outputs and child
// processes are registered here while they live; on SIGINT, SIGTERM or SIGHUP the handler
// that InstallCleanupHandlers sets removes every registered temporary, sends SIGTERM to
// every registered child, and then lets the signal end the process as it would have. A
// process killed outright (SIGKILL) cannot clean up: its temporaries are swept by the next
// drillkit that writes into the same folder (SweepStaleTemporaries).

// Installs the handler for SIGINT, SIGTERM and SIGHUP. Call once, at the start of main.
void InstallCleanupHandlers();

// The temporary a target is written through: `.NAME.tmp.PID` beside it.
std::filesystem::path TemporaryFor(const std::filesystem::path& target);

// Registers `path` for removal by the signal handler; returns the slot to release. Throws
// drillkit::Error when more than 256 temporaries are live at once.
int RegisterTemporary(const std::string& path);
void ReleaseTemporary(int slot);

// A working file written on the way to `target` (at TemporaryFor(target)): registered for
// removal on a stop signal, and removed when this goes out of scope.
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& target);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int slot_ = -1;
};

// Registers a child process for SIGTERM by the signal handler.
void RegisterChild(pid_t pid);
void ReleaseChild(pid_t pid);

// Removes the `.NAME.tmp.PID` files in `folder` whose process is no longer alive.
void SweepStaleTemporaries(const std::filesystem::path& folder);

// Runs `argv` (argv[0] found on PATH) as a registered child with its standard input,
// output and error from and to the given files ("" keeps the parent's output and error,
// and reads /dev/null; the same file for both interleaves them); the child gets SIGTERM should this
// process die. Returns its exit code, or 128 + the signal that ended it; 127 when it could not be
// started.
int RunChildProcess(const std::vector<std::string>& argv,
                    const std::string& stdin_path,
                    const std::string& stdout_path,
                    const std::string& stderr_path);

// A descriptor of this process that a child gets as `child_fd` (3 to 63); at most
// kMaxInheritedFds of them.
struct InheritedFd {
  int fd;
  int child_fd;
};
inline constexpr std::size_t kMaxInheritedFds = 8;

// RunChildProcess in two halves, for a child that lives while this process talks to it:
// starts it as a registered child with `inherited` descriptors besides the standard three
// (every other descriptor opened close-on-exec stays closed to it), returning its pid or -1;
// then waits for it to end and releases it, returning what RunChildProcess returns (128 +
// SIGTERM for a child the stop signal's handler ended and reaped first: never a success).
pid_t StartChildProcess(const std::vector<std::string>& argv,
                        const std::string& stdin_path,
                        const std::string& stdout_path,
                        const std::string& stderr_path,
                        const std::vector<InheritedFd>& inherited);
int WaitChildProcess(pid_t pid);

}  // namespace drillkit
