// One child process of a host tool: spawned from a program or forked to run a function, waited
// for with a timeout, stopped with SIGTERM and then SIGKILL, always reaped. eta_team's nodes,
// the firmware-in-the-loop team's QEMUs and the CBC reference solve use it (host only).
#pragma once
#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace eta::sim {

/// Where a child's standard stream goes.
enum class Stdio : std::uint8_t {
  Inherit,  ///< the parent's
  Null,     ///< /dev/null
  Pipe,     ///< a pipe to the parent (in_fd() for stdin, out_fd() for stdout)
  File,     ///< a file, truncated (stdin: read from it)
};

/// How to start a child.
struct SpawnOptions {
  Stdio in = Stdio::Inherit, out = Stdio::Inherit, err = Stdio::Inherit;
  std::string in_file, out_file, err_file;  ///< for Stdio::File; out and err may name the same file
  bool search_path = false;  ///< look argv[0] up on PATH (else it is a path)
};

/// "exit code N", "signal N" or "status N" for a waitpid() status.
std::string describe_exit(int status);

class ChildProcess {
 public:
  /// How long terminate() waits after SIGTERM before SIGKILL [ms].
  static constexpr int kGraceMs = 2000;

  ChildProcess() = default;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  /// Stops the child if it still runs (terminate()) and closes the pipes.
  ~ChildProcess();

  /// Starts argv[0] with argv. An exec failure shows as exit code 127. @return empty, else the error.
  std::string spawn(const std::vector<std::string>& argv, const SpawnOptions& o);
  /// Runs fn in a forked copy of this process (stdio as o), with the write end of a result pipe
  /// whose read end is result_fd(); fn's return value is the child's exit code. The parent's
  /// buffered output is flushed before the fork. @return empty, else the error.
  std::string fork_call(const std::function<int(int result_fd)>& fn, const SpawnOptions& o);

  pid_t pid() const { return pid_; }
  bool started() const { return pid_ > 0; }
  /// The parent's ends of the pipes (-1 where there is none, or after close_in()/close_out()).
  int in_fd() const { return in_; }
  int out_fd() const { return out_; }
  int result_fd() const { return result_; }  ///< fork_call()'s result pipe
  void close_in();
  void close_out();  ///< also the result pipe

  /// Reaps the child if it has exited, without blocking. @return true while it runs.
  bool running();
  /// Waits up to timeout_ms (negative: until it exits, through EINTR). @return true once it exited.
  bool wait(int timeout_ms);
  /// SIGTERM, up to grace_ms for it to exit, then SIGKILL and a blocking wait. @return true
  /// when a signal had to be sent (it was still running).
  bool terminate(int grace_ms = kGraceMs);
  /// Sends SIGTERM to every child still running, waits up to grace_ms for all of them
  /// together, then SIGKILL. @return how many had to be signalled.
  static int terminate_all(const std::vector<ChildProcess*>& children, int grace_ms = kGraceMs);

  bool exited() const { return exited_; }
  int status() const { return status_; }  ///< waitpid() status, once exited()
  /// Exited with code 0.
  bool succeeded() const;

 private:
  std::string start(const SpawnOptions& o, bool result_pipe, const std::function<void(int)>& in_child);
  void release() noexcept;

  pid_t pid_ = -1;
  int in_ = -1, out_ = -1, result_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

}  // namespace eta::sim
