#include "core/sweep/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace rotorlab {
namespace {

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

// What runs in the child between fork and exec: only async-signal-safe calls.
[[noreturn]] void exec_child(const std::vector<char*>& args, int out_fd, int err_fd, pid_t parent, int error_pipe) {
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
  // A parent that ignores a signal would hand that on through exec; the children must
  // react to Ctrl-C and scancel like any program.
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  if (out_fd >= 0) ::dup2(out_fd, STDOUT_FILENO);
  if (err_fd >= 0) ::dup2(err_fd, STDERR_FILENO);
  ::execvp(args[0], args.data());
  const int e = errno;
  (void)!::write(error_pipe, &e, sizeof e);
  ::_exit(127);
}

// Forks and execs; exec failures (no such program) come back through a close-on-exec
// pipe as an exception instead of a mysterious exit code 127. A negative descriptor
// leaves that stream inherited.
pid_t spawn(const std::vector<std::string>& argv, int out_fd, int err_fd) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(pipe_fds[0]);
    exec_child(args, out_fd, err_fd, parent, pipe_fds[1]);
  }
  ::close(pipe_fds[1]);
  int e = 0;
  ssize_t n;
  while ((n = ::read(pipe_fds[0], &e, sizeof e)) < 0 && errno == EINTR) {
  }
  ::close(pipe_fds[0]);
  if (n == sizeof e) {
    wait_child(pid);
    throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(e));
  }
  return pid;
}

}  // namespace

pid_t start_child(const std::vector<std::string>& argv, const std::string& log) {
  int fd = -1;
  if (!log.empty()) {
    fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot open " + log + ": " + std::strerror(errno));
  }
  try {
    const pid_t pid = spawn(argv, fd, fd);
    if (fd >= 0) ::close(fd);
    return pid;
  } catch (...) {
    if (fd >= 0) ::close(fd);
    throw;
  }
}

int wait_child(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  return exit_code(status);
}

int poll_child(pid_t pid) {
  int status = 0;
  pid_t r;
  while ((r = ::waitpid(pid, &status, WNOHANG)) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  return r == 0 ? -1 : exit_code(status);
}

int run_program(const std::vector<std::string>& argv, std::string& output, bool merge_stderr) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  pid_t pid;
  try {
    pid = spawn(argv, fds[1], merge_stderr ? fds[1] : -1);
  } catch (...) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw;
  }
  ::close(fds[1]);
  output.clear();
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buffer, sizeof buffer)) != 0) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    output.append(buffer, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  return wait_child(pid);
}

std::string this_executable() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

}  // namespace rotorlab
