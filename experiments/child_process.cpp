#include "experiments/child_process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

extern char** environ;

namespace handsim {

namespace {

// The exit status of a finished child (128 + signal when killed).
int waitFor(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// posix_spawnp(argv) with the file actions given; returns the pid or -1 (errno set).
pid_t spawn(const std::vector<std::string>& argv, posix_spawn_file_actions_t* actions) {
  if (argv.empty()) throw std::invalid_argument("runProcess: empty argument vector");
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, args[0], actions, nullptr, args.data(), environ);
  if (rc != 0) {
    errno = rc;
    return -1;
  }
  return pid;
}

}  // namespace

int runProcess(const std::vector<std::string>& argv, const ChildIo& io) {
  posix_spawn_file_actions_t fa;
  ::posix_spawn_file_actions_init(&fa);
  if (!io.stdout_path.empty())
    ::posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, io.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (io.discard_stderr) ::posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  const pid_t pid = spawn(argv, &fa);
  ::posix_spawn_file_actions_destroy(&fa);
  return pid < 0 ? 127 : waitFor(pid);
}

int runCapture(const std::vector<std::string>& argv, std::string& out, bool with_stderr) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t fa;
  ::posix_spawn_file_actions_init(&fa);
  ::posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
  if (with_stderr) ::posix_spawn_file_actions_adddup2(&fa, fds[1], STDERR_FILENO);
  ::posix_spawn_file_actions_addclose(&fa, fds[0]);
  ::posix_spawn_file_actions_addclose(&fa, fds[1]);
  const pid_t pid = spawn(argv, &fa);
  ::posix_spawn_file_actions_destroy(&fa);
  ::close(fds[1]);
  char buf[4096];
  for (ssize_t n; pid >= 0 && (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    out.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  return pid < 0 ? 127 : waitFor(pid);
}

std::string pythonInterpreter() {
  std::error_code ec;
  return std::filesystem::exists("/usr/bin/python3", ec) ? "/usr/bin/python3" : "python3";
}

}  // namespace handsim
