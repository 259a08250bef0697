#pragma once
// A child process with its stdout/stderr captured line by line: used by the launcher to
// supervise components and by contract tests to run one component as a black box.

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace humanav::process {

struct SpawnOptions {
  std::vector<std::string> argv;              // argv[0] is the executable (path or name in PATH)
  std::map<std::string, std::string> env;     // added to / overriding the parent's environment
  std::string working_directory;              // empty: the parent's
  bool new_process_group = true;              // so a signal reaches the child's children too
};

/// How a child ended.
struct ExitStatus {
  bool exited = false;     // normal exit with code
  int code = 0;
  bool signaled = false;   // killed by signal
  int signal = 0;
  bool success() const { return exited && code == 0; }
  std::string describe() const;
};

class Subprocess {
 public:
  /// Receives each complete output line (without newline); `is_stderr` tells the stream.
  using LineHandler = std::function<void(const std::string& line, bool is_stderr)>;

  /// Starts the child; throws std::runtime_error when it cannot be started.
  explicit Subprocess(const SpawnOptions& options);
  /// Kills (SIGKILL) and reaps a child that is still running.
  ~Subprocess();
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  /// How the child ended, once it has been reaped (by running(), wait() or stop()).
  const std::optional<ExitStatus>& status() const { return status_; }
  /// Sends `sig` to the child (its whole process group when it has one).
  void signal(int sig);
  /// Reads output that is available within `timeout` and hands complete lines to `handler`
  /// (or keeps them for lines() when none is set). Returns false once both pipes are closed.
  bool poll_output(std::chrono::milliseconds timeout);
  /// Waits for the child to end, reading its output meanwhile; nullopt on timeout.
  std::optional<ExitStatus> wait(std::chrono::milliseconds timeout);
  /// SIGTERM, then SIGKILL after `grace`; returns how it ended.
  ExitStatus stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));

  void set_line_handler(LineHandler handler) { handler_ = std::move(handler); }
  /// Lines collected so far when no handler is set (stdout and stderr interleaved).
  const std::vector<std::string>& lines() const { return lines_; }
  /// File descriptors of the output pipes (for a caller multiplexing many children).
  int stdout_fd() const { return out_fd_; }
  int stderr_fd() const { return err_fd_; }
  /// Reads what is available now on `fd` (one of the two above) without blocking.
  void read_available(int fd);

 private:
  void deliver(std::string& buffer, bool is_stderr, bool flush);
  bool reap(int flags);

  pid_t pid_ = -1;
  bool group_ = true;
  int out_fd_ = -1, err_fd_ = -1;
  std::string out_buf_, err_buf_;
  std::optional<ExitStatus> status_;
  LineHandler handler_;
  std::vector<std::string> lines_;
};

/// Finds an executable: a path containing '/' as is, otherwise $HUMANAV_BIN_DIR, then PATH.
std::string find_executable(const std::string& name);

}  // namespace humanav::process
