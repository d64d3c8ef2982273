#include "io/subprocess.hpp"

#include <algorithm>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "core/error.hpp"

extern char** environ;

namespace stinr::io {

std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(ss, d, ':');) {
    const std::string f = (d.empty() ? "." : d) + "/" + name;
    if (access(f.c_str(), X_OK) == 0) return f;
  }
  return "";
}

namespace {

// Both pipes drained together, so a program that fills one while we wait on the other cannot
// block either side; both are closed on return.
void drain(int out_fd, int err_fd, size_t max_out, ProgramOutput& r) {
  constexpr size_t kMaxErr = 64 << 10;
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  char buf[1 << 16];
  while (fds[0].fd >= 0 || fds[1].fd >= 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        close(fds[i].fd);
        fds[i].fd = -1;
        continue;
      }
      std::string& dst = i == 0 ? r.out : r.err;
      const size_t cap = i == 0 ? max_out : kMaxErr;
      if (dst.size() + size_t(n) > cap) {
        dst.append(buf, cap - dst.size());
        if (i == 0) {  // stop reading: the caller refuses output this large
          r.out_too_large = true;
          for (auto& f : fds)
            if (f.fd >= 0) close(f.fd), f.fd = -1;
          return;
        }
      } else {
        dst.append(buf, size_t(n));
      }
    }
  }
}

}  // namespace

ProgramOutput run_program(const std::vector<std::string>& args, size_t max_out, size_t expect_out) {
  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0) bad_input(args[0] + ": cannot make a pipe (" + std::strerror(errno) + ")");
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    close(out_pipe[0]), close(out_pipe[1]);
    bad_input(args[0] + ": cannot make a pipe (" + std::strerror(errno) + ")");
  }
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err_pipe[1], 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(out_pipe[1]), close(err_pipe[1]);
  if (rc != 0) {
    close(out_pipe[0]), close(err_pipe[0]);
    bad_input(args[0] + ": cannot start it (" + std::strerror(rc) + ")");
  }
  ProgramOutput r;
  r.out.reserve(std::min(expect_out, max_out));  // no doubling copies of a large output
  drain(out_pipe[0], err_pipe[0], max_out, r);
  if (r.out_too_large) kill(pid, SIGKILL);  // drain closed both pipes
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace stinr::io
