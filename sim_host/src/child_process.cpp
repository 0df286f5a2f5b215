#include "eta/sim/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace eta::sim {
namespace {

std::uint64_t monotonic_ms() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000u + static_cast<std::uint64_t>(ts.tv_nsec) / 1000000u;
}

/// In the child: points fd at what `how` says. @return false when it could not.
bool redirect(int fd, Stdio how, const std::string& file, int pipe_end) {
  switch (how) {
    case Stdio::Inherit: return true;
    case Stdio::Pipe: return dup2(pipe_end, fd) >= 0;
    case Stdio::Null:
    case Stdio::File: {
      const char* path = how == Stdio::Null ? "/dev/null" : file.c_str();
      const int flags = fd == 0 ? O_RDONLY : O_WRONLY | O_CREAT | O_TRUNC;
      const int f = open(path, flags, 0644);
      if (f < 0) return false;
      const bool ok = dup2(f, fd) >= 0;
      close(f);
      return ok;
    }
  }
  return false;
}

}  // namespace

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "signal " + std::to_string(WTERMSIG(status));
  return "status " + std::to_string(status);
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept { *this = std::move(other); }

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    release();
    pid_ = std::exchange(other.pid_, -1);
    in_ = std::exchange(other.in_, -1);
    out_ = std::exchange(other.out_, -1);
    result_ = std::exchange(other.result_, -1);
    exited_ = std::exchange(other.exited_, false);
    status_ = std::exchange(other.status_, 0);
  }
  return *this;
}

ChildProcess::~ChildProcess() { release(); }

void ChildProcess::release() noexcept {
  if (pid_ > 0 && !exited_) (void)terminate();
  close_in();
  close_out();
}

void ChildProcess::close_in() {
  if (in_ >= 0) close(in_);
  in_ = -1;
}

void ChildProcess::close_out() {
  if (out_ >= 0) close(out_);
  out_ = -1;
  if (result_ >= 0) close(result_);
  result_ = -1;
}

std::string ChildProcess::start(const SpawnOptions& o, bool result_pipe, const std::function<void(int)>& in_child) {
  if (pid_ > 0) return "a child is already started";
  int to_child[2] = {-1, -1}, from_child[2] = {-1, -1}, result[2] = {-1, -1};
  const auto close_all = [&]() {
    for (int fd : {to_child[0], to_child[1], from_child[0], from_child[1], result[0], result[1]}) {
      if (fd >= 0) close(fd);
    }
  };
  if ((o.in == Stdio::Pipe && pipe2(to_child, O_CLOEXEC) != 0) || (o.out == Stdio::Pipe && pipe2(from_child, O_CLOEXEC) != 0) ||
      (result_pipe && pipe2(result, O_CLOEXEC) != 0)) {
    const std::string e = std::string("pipe: ") + std::strerror(errno);
    close_all();
    return e;
  }
  std::fflush(nullptr);  // the child must not write the parent's buffered output a second time
  const pid_t pid = fork();
  if (pid < 0) {
    const std::string e = std::string("fork: ") + std::strerror(errno);
    close_all();
    return e;
  }
  if (pid == 0) {
    const bool ok = redirect(0, o.in, o.in_file, to_child[0]) && redirect(1, o.out, o.out_file, from_child[1]) &&
                    (o.err == Stdio::File && o.out == Stdio::File && o.err_file == o.out_file ? dup2(1, 2) >= 0
                                                                                              : redirect(2, o.err, o.err_file, -1));
    if (!ok) _exit(126);
    in_child(result[1]);
    _exit(127);
  }
  for (int fd : {to_child[0], from_child[1], result[1]}) {
    if (fd >= 0) close(fd);
  }
  pid_ = pid;
  in_ = to_child[1];
  out_ = from_child[0];
  result_ = result[0];
  exited_ = false;
  status_ = 0;
  return "";
}

std::string ChildProcess::spawn(const std::vector<std::string>& argv, const SpawnOptions& o) {
  if (argv.empty()) return "no program to start";
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  return start(o, false, [&](int) {
    if (o.search_path) {
      execvp(args[0], args.data());
    } else {
      execv(args[0], args.data());
    }
  });
}

std::string ChildProcess::fork_call(const std::function<int(int result_fd)>& fn, const SpawnOptions& o) {
  return start(o, true, [&](int result_fd) { _exit(fn(result_fd)); });
}

bool ChildProcess::running() {
  if (pid_ <= 0 || exited_) return false;
  int st = 0;
  const pid_t r = waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    exited_ = true;
    status_ = st;
    return false;
  }
  return true;
}

bool ChildProcess::wait(int timeout_ms) {
  if (pid_ <= 0) return false;
  if (exited_) return true;
  if (timeout_ms < 0) {
    int st = 0;
    while (waitpid(pid_, &st, 0) < 0) {
      if (errno != EINTR) return false;
    }
    exited_ = true;
    status_ = st;
    return true;
  }
  const std::uint64_t until = monotonic_ms() + static_cast<std::uint64_t>(timeout_ms);
  while (running()) {
    if (monotonic_ms() >= until) return false;
    usleep(5000);
  }
  return exited_;
}

bool ChildProcess::terminate(int grace_ms) {
  ChildProcess* self = this;
  return terminate_all({self}, grace_ms) > 0;
}

int ChildProcess::terminate_all(const std::vector<ChildProcess*>& children, int grace_ms) {
  int signalled = 0;
  for (ChildProcess* c : children) {
    if (c->running()) {
      kill(c->pid_, SIGTERM);
      ++signalled;
    }
  }
  const std::uint64_t until = monotonic_ms() + static_cast<std::uint64_t>(grace_ms > 0 ? grace_ms : 0);
  for (;;) {
    bool any = false;
    for (ChildProcess* c : children) any = c->running() || any;
    if (!any || monotonic_ms() >= until) break;
    usleep(5000);
  }
  for (ChildProcess* c : children) {
    if (c->running()) kill(c->pid_, SIGKILL);
    (void)c->wait(-1);
  }
  return signalled;
}

bool ChildProcess::succeeded() const { return exited_ && WIFEXITED(status_) && WEXITSTATUS(status_) == 0; }

}  // namespace eta::sim
