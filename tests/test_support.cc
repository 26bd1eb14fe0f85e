#include "tests/test_support.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

namespace drillkit::testing {
namespace {

std::string ShellQuote(const std::string& word) {
  std::string quoted = "'";
  for (const char c : word) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

}  // namespace

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

TempDir::TempDir() {
  std::random_device seed_source;
  std::mt19937_64 names(seed_source());
  std::string name = "drillkit-test-";
  name.append(std::to_string(names()));
  path_ = std::filesystem::temp_directory_path() / name;
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::string TempDir::Write(const std::string& name, const std::string& content) const {
  const std::filesystem::path file = path_ / name;
  std::ofstream out(file, std::ios::binary);
  out << content;
  return file.string();
}

std::vector<std::string> TempDir::Entries() const {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(path_)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

RunResult RunDrillkit(const std::vector<std::string>& args, const std::string& input_path) {
  return RunProgram(DRILLKIT_BINARY, args, input_path);
}

RunResult RunProgram(const std::string& program,
                     const std::vector<std::string>& args,
                     const std::string& input_path) {
  const TempDir capture;
  const auto out_path = capture.path() / "out";
  const auto err_path = capture.path() / "err";
  std::string command = ShellQuote(program);
  for (const auto& arg : args) command += " " + ShellQuote(arg);
  command += " >" + ShellQuote(out_path.string()) + " 2>" + ShellQuote(err_path.string()) + " <" +
             ShellQuote(input_path);
  const int status = std::system(command.c_str());
  RunResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadText(out_path);
  result.err = ReadText(err_path);
  return result;
}

pid_t StartDrillkit(const std::vector<std::string>& args,
                    const std::string& out_path,
                    const std::string& err_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    const auto open_or_null = [](const std::string& path, int flags) {
      return open(path.empty() ? "/dev/null" : path.c_str(), flags, 0644);
    };
    dup2(open("/dev/null", O_RDONLY), 0);
    dup2(open_or_null(out_path, O_WRONLY | O_CREAT | O_TRUNC), 1);
    dup2(open_or_null(err_path, O_WRONLY | O_CREAT | O_TRUNC), 2);
    std::vector<char*> argv = {const_cast<char*>(DRILLKIT_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(DRILLKIT_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

MeasuredRun RunDrillkitMeasured(const std::vector<std::string>& args, double limit_s) {
  const TempDir capture;
  const std::string out_path = (capture.path() / "out").string();
  const std::string err_path = (capture.path() / "err").string();
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = StartDrillkit(args, out_path, err_path);
  MeasuredRun run;
  int status = 0;
  struct rusage usage {};
  while (true) {
    const pid_t done = wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (run.seconds > limit_s && !run.killed) {
      kill(pid, SIGKILL);
      run.killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.peak_kb = usage.ru_maxrss;
  run.result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.result.out = ReadText(out_path);
  run.result.err = ReadText(err_path);
  return run;
}

bool Sanitized() {
#ifdef DRILLKIT_TEST_SANITIZED
  return true;
#else
  return false;
#endif
}

std::string SourcePath(const std::string& relative) {
  return (std::filesystem::path(DRILLKIT_SOURCE_DIR) / relative).string();
}

int LineCount(const std::string& text) {
  if (text.empty()) return 0;
  int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  if (text.back() != '\n') ++lines;
  return lines;
}

}  // namespace drillkit::testing
