#include "cli/step_worker.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/run.h"
#include "core/cleanup.h"

namespace drillkit::cli {
namespace {

// One line from `fd` (without its newline); false at the end of the stream before any byte.
bool ReadLine(int fd, std::string& line) {
  line.clear();
  char c = 0;
  for (;;) {
    const ssize_t n = ::read(fd, &c, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    if (c == '\n') return true;
    line += c;
  }
}

// All of `text` to a socket; false when its other end is gone (no SIGPIPE).
bool SendAll(int fd, const std::string& text) {
  std::size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = ::send(fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

int ServeSteps(int requests, int replies) {
  for (std::string line; ReadLine(requests, line);) {
    int code = 127;
    const nlohmann::json request = nlohmann::json::parse(line, nullptr, false);
    // A request not of this shape (none of batch's) is answered 127, as a step not started.
    const bool well_formed =
        request.is_object() && request.contains("args") && request["args"].is_array() &&
        std::all_of(request["args"].begin(), request["args"].end(),
                    [](const nlohmann::json& arg) { return arg.is_string(); }) &&
        request.contains("log") && request["log"].is_string();
    if (well_formed) {
      std::vector<std::string> argv = {"drillkit"};
      for (const auto& arg : request["args"]) argv.push_back(arg.get<std::string>());
      const std::string log = request["log"].get<std::string>();
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd >= 0) {
        std::cout.flush();
        std::cerr.flush();
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::close(fd);
        code = RunDrillkit(argv);
        std::cout.flush();
        std::cerr.flush();
        std::fflush(nullptr);
      }
    }
    if (!SendAll(replies, std::to_string(code) + "\n")) return 0;
  }
  return 0;
}

StepWorker::StepWorker(std::string program) : program_(std::move(program)) {}

StepWorker::~StepWorker() {
  Stop();
}

bool StepWorker::Start() {
  int to_worker[2], from_worker[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, to_worker) != 0) return false;
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, from_worker) != 0) {
    ::close(to_worker[0]), ::close(to_worker[1]);
    return false;
  }
  // Its standard output is not batch's (result lines); each step's goes to the step's log.
  pid_ = StartChildProcess({program_, kStepWorkerArgument}, "", "/dev/null", "",
                           {{to_worker[1], kStepRequestFd}, {from_worker[1], kStepReplyFd}});
  ::close(to_worker[1]);
  ::close(from_worker[1]);
  requests_ = to_worker[0];
  replies_ = from_worker[0];
  if (pid_ < 0) Stop();
  return pid_ >= 0;
}

void StepWorker::Stop() {
  for (int* fd : {&requests_, &replies_}) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
  }
  if (pid_ >= 0) WaitChildProcess(pid_);  // the worker ends at the end of its requests
  pid_ = -1;
}

int StepWorker::Run(const std::vector<std::string>& args, const std::string& log) {
  const std::string request = nlohmann::json{{"args", args}, {"log", log}}.dump() + "\n";
  // A worker found gone before it took the request (it died after its last step) is
  // replaced and the request sent again: the step never started.
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (pid_ < 0 && !Start()) return 127;
    if (SendAll(requests_, request)) break;
    Stop();
    if (attempt == 1) return 127;
  }
  std::string reply;
  if (ReadLine(replies_, reply)) {
    try {
      return std::stoi(reply);
    } catch (const std::exception&) {
      return 127;
    }
  }
  // The worker ended during the step: what ended it is the step's result.
  ::close(requests_), ::close(replies_);
  requests_ = replies_ = -1;
  const int code = WaitChildProcess(pid_);
  pid_ = -1;
  return code;
}

}  // namespace drillkit::cli
