#include <humanav/process/subprocess.hpp>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace humanav::process {
namespace {

void close_fd(int& fd) {
  if (fd >= 0) close(fd);
  fd = -1;
}

std::vector<std::string> merged_environment(const std::map<std::string, std::string>& extra) {
  std::map<std::string, std::string> env;
  for (char** e = environ; *e; ++e) {
    std::string kv(*e);
    auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (auto& [k, v] : extra) env[k] = v;
  std::vector<std::string> out;
  for (auto& [k, v] : env) out.push_back(k + "=" + v);
  return out;
}

std::vector<char*> c_strings(std::vector<std::string>& v) {
  std::vector<char*> out;
  for (auto& s : v) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

bool is_executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

}  // namespace

std::string ExitStatus::describe() const {
  if (exited) return "exit code " + std::to_string(code);
  if (signaled) return std::string("signal ") + strsignal(signal);
  return "running";
}

std::string find_executable(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  if (const char* bin = std::getenv("HUMANAV_BIN_DIR")) {
    std::string p = std::string(bin) + "/" + name;
    if (is_executable(p)) return p;
  }
  if (const char* path = std::getenv("PATH")) {
    std::string dirs(path);
    size_t start = 0;
    while (start <= dirs.size()) {
      size_t end = dirs.find(':', start);
      if (end == std::string::npos) end = dirs.size();
      std::string p = dirs.substr(start, end - start) + "/" + name;
      if (is_executable(p)) return p;
      start = end + 1;
    }
  }
  throw std::runtime_error("executable not found: " + name + " (looked in $HUMANAV_BIN_DIR and PATH)");
}

Subprocess::Subprocess(const SpawnOptions& options) : group_(options.new_process_group) {
  if (options.argv.empty()) throw std::runtime_error("Subprocess: empty argv");
  std::string exe = find_executable(options.argv[0]);
  int out[2], err[2], ready[2];
  if (pipe2(out, O_CLOEXEC) || pipe2(err, O_CLOEXEC) || pipe2(ready, O_CLOEXEC))
    throw std::runtime_error(std::string("pipe: ") + strerror(errno));
  auto args = options.argv;
  auto env = merged_environment(options.env);
  auto cargs = c_strings(args);
  auto cenv = c_strings(env);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + strerror(errno));
  if (pid_ == 0) {
    // Child: only async-signal-safe calls until exec.
    if (options.new_process_group) setpgid(0, 0);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);  // the parent may block SIGINT/SIGTERM
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    if (!options.working_directory.empty() && chdir(options.working_directory.c_str()) != 0) {
      int e = errno;
      (void)!write(ready[1], &e, sizeof e);
      _exit(127);
    }
    execve(exe.c_str(), cargs.data(), cenv.data());
    int e = errno;
    (void)!write(ready[1], &e, sizeof e);
    _exit(127);
  }
  if (options.new_process_group) setpgid(pid_, pid_);  // avoid the race with the child's setpgid
  close(out[1]);
  close(err[1]);
  close(ready[1]);
  out_fd_ = out[0];
  err_fd_ = err[0];
  fcntl(out_fd_, F_SETFL, O_NONBLOCK);
  fcntl(err_fd_, F_SETFL, O_NONBLOCK);
  int child_errno = 0;
  ssize_t n = read(ready[0], &child_errno, sizeof child_errno);  // EOF on successful exec (CLOEXEC)
  close(ready[0]);
  if (n == sizeof child_errno) {
    reap(0);
    close_fd(out_fd_);
    close_fd(err_fd_);
    throw std::runtime_error("cannot start " + exe + ": " + strerror(child_errno));
  }
}

Subprocess::~Subprocess() {
  if (running()) {
    signal(SIGKILL);
    reap(0);
  }
  close_fd(out_fd_);
  close_fd(err_fd_);
}

bool Subprocess::reap(int flags) {
  if (status_) return true;
  int st = 0;
  pid_t r = waitpid(pid_, &st, flags);
  if (r != pid_) return false;
  ExitStatus s;
  if (WIFEXITED(st)) {
    s.exited = true;
    s.code = WEXITSTATUS(st);
  } else if (WIFSIGNALED(st)) {
    s.signaled = true;
    s.signal = WTERMSIG(st);
  }
  status_ = s;
  return true;
}

bool Subprocess::running() { return !reap(WNOHANG); }

void Subprocess::signal(int sig) {
  if (status_) return;
  if (group_) kill(-pid_, sig);
  else kill(pid_, sig);
}

void Subprocess::deliver(std::string& buffer, bool is_stderr, bool flush) {
  size_t start = 0, nl;
  while ((nl = buffer.find('\n', start)) != std::string::npos) {
    std::string line = buffer.substr(start, nl - start);
    if (handler_) handler_(line, is_stderr);
    else lines_.push_back(line);
    start = nl + 1;
  }
  buffer.erase(0, start);
  if (flush && !buffer.empty()) {
    if (handler_) handler_(buffer, is_stderr);
    else lines_.push_back(buffer);
    buffer.clear();
  }
}

void Subprocess::read_available(int fd) {
  bool is_err = fd == err_fd_;
  int& own = is_err ? err_fd_ : out_fd_;
  std::string& buf = is_err ? err_buf_ : out_buf_;
  char chunk[4096];
  for (;;) {
    ssize_t n = read(own, chunk, sizeof chunk);
    if (n > 0) {
      buf.append(chunk, static_cast<size_t>(n));
      continue;
    }
    if (n == 0) {  // EOF
      deliver(buf, is_err, true);
      close_fd(own);
    } else if (errno != EAGAIN && errno != EINTR) {
      close_fd(own);
    }
    break;
  }
  deliver(buf, is_err, false);
}

bool Subprocess::poll_output(std::chrono::milliseconds timeout) {
  pollfd fds[2];
  int n = 0;
  if (out_fd_ >= 0) fds[n++] = {out_fd_, POLLIN, 0};
  if (err_fd_ >= 0) fds[n++] = {err_fd_, POLLIN, 0};
  if (n == 0) return false;
  int r = ::poll(fds, n, static_cast<int>(timeout.count()));
  if (r <= 0) return true;
  for (int i = 0; i < n; ++i)
    if (fds[i].revents) read_available(fds[i].fd);
  return out_fd_ >= 0 || err_fd_ >= 0;
}

std::optional<ExitStatus> Subprocess::wait(std::chrono::milliseconds timeout) {
  auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (reap(WNOHANG)) {
      // What the child wrote is in the pipes now; a grandchild may keep them open, so read
      // what is there instead of waiting for EOF.
      if (out_fd_ >= 0) read_available(out_fd_);
      if (err_fd_ >= 0) read_available(err_fd_);
      return status_;
    }
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return std::nullopt;
    if (!poll_output(std::min(left, std::chrono::milliseconds(20)))) usleep(5000);  // pipes closed, not reaped yet
  }
}

ExitStatus Subprocess::stop(std::chrono::milliseconds grace) {
  signal(SIGTERM);
  if (auto s = wait(grace)) return *s;
  signal(SIGKILL);
  return *wait(std::chrono::milliseconds(5000));
}

}  // namespace humanav::process
