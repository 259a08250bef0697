#include <humanav/launch/supervisor.hpp>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <poll.h>
#include <stdexcept>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

namespace humanav::launch {
namespace {

using std::chrono::milliseconds;

// The longest poll() sleeps when nothing is due: a safety net, exits wake poll() through the
// children's pidfds.
constexpr milliseconds kMaxPollInterval{200};
// Without pidfds (kernels before 5.3), how often exits are looked for.
constexpr milliseconds kExitPollInterval{10};

// A file descriptor that becomes readable when `pid` ends; -1 on kernels before 5.3. The raw
// system call: glibc 2.36's <sys/pidfd.h> cannot be linked from C++.
int open_pidfd(pid_t pid) { return static_cast<int>(syscall(SYS_pidfd_open, pid, 0)); }

std::string seconds_text(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", seconds);
  return buf;
}

double to_seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

// True once the child has ended, without reaping it: the zombie keeps its pid, and with it the
// id of its process group, reserved while the group is cleaned up.
bool has_ended(pid_t pid) {
  siginfo_t info{};
  if (waitid(P_PID, pid, &info, WEXITED | WNOHANG | WNOWAIT) != 0) return errno == ECHILD;
  return info.si_pid == pid;
}

}  // namespace

struct Supervisor::Child {
  explicit Child(ChildSpec s, BackoffPolicy policy) : spec(std::move(s)), backoff(policy) {}
  ~Child() { close_pidfd(); }

  void close_pidfd() {
    if (pidfd >= 0) close(pidfd);
    pidfd = -1;
  }

  ChildSpec spec;
  std::unique_ptr<process::Subprocess> process;
  int pidfd = -1;        // readable once the process has ended: wakes poll() on an exit
  State state = State::pending;
  RestartBackoff backoff;
  Clock::time_point started_at{};
  Clock::time_point restart_at{};
  bool ready = false;    // a service printed its ready line
  bool killed = false;   // SIGKILL sent because SIGTERM did not end it in time
  ChildReport report;
};

std::string_view Supervisor::state_name(State state) {
  switch (state) {
    case State::pending: return "pending";
    case State::running: return "running";
    case State::waiting_restart: return "waiting-restart";
    case State::finished: return "finished";
    case State::failed: return "failed";
    case State::config_error: return "config-error";
    case State::stopped: return "stopped";
  }
  return "?";
}

std::string_view to_string(Ending ending) {
  switch (ending) {
    case Ending::stop_requested: return "stop-requested";
    case Ending::duration_elapsed: return "duration-elapsed";
    case Ending::all_finished: return "all-finished";
    case Ending::service_failed: return "service-failed";
  }
  return "?";
}

int RunResult::exit_code() const {
  if (configuration_error) return kConfigurationErrorExitCode;
  return failure ? 1 : 0;
}

Supervisor::Supervisor(std::vector<ChildSpec> children, OutputSink sink, SupervisorOptions options)
    : sink_(std::move(sink)), options_(options) {
  if (pipe2(wake_pipe_, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error("Supervisor: cannot create a pipe");
  for (auto& spec : children) {
    auto child = std::make_unique<Child>(std::move(spec), options_.backoff);
    child->report.name = child->spec.name;
    child->report.host = child->spec.host;
    child->report.executable = child->spec.spawn.argv.empty() ? "" : child->spec.spawn.argv[0];
    child->report.restart_policy = std::string(to_string(child->spec.restart));
    children_.push_back(std::move(child));
  }
}

Supervisor::~Supervisor() {
  children_.clear();  // kills and reaps what still runs
  close(wake_pipe_[0]);
  close(wake_pipe_[1]);
}

void Supervisor::request_stop() {
  stop_requests_.fetch_add(1);
  char byte = 1;
  (void)!write(wake_pipe_[1], &byte, 1);
}

RunResult Supervisor::run(std::optional<milliseconds> duration) {
  run_started_ = Clock::now();
  std::optional<Clock::time_point> deadline;
  if (duration) deadline = run_started_ + *duration;
  RunResult result;
  if (start_services()) {
    for (auto& c : children_)
      if (!c->spec.service && stop_requests_ == 0) start(*c);
    supervise(deadline, result);
  } else {
    result.ending = stop_requests_ > 0 ? Ending::stop_requested : Ending::service_failed;
    result.failure = result.ending == Ending::service_failed;
  }
  stop_all(false);
  stop_all(true);
  result.elapsed_s = to_seconds(Clock::now() - run_started_);
  for (auto& c : children_) {
    result.configuration_error |= c->state == State::config_error;
    result.failure |= c->state == State::failed;
  }
  return result;
}

bool Supervisor::start_services() {
  auto deadline = Clock::now() + options_.service_ready_timeout;
  for (auto& c : children_) {
    if (!c->spec.service) continue;
    start(*c);
    while (c->state == State::running && !c->ready) {
      if (stop_requests_ > 0) return false;
      if (Clock::now() >= deadline) {
        notice(c->spec.name + " did not print \"" + c->spec.ready_line + "\" within " +
               seconds_text(to_seconds(options_.service_ready_timeout)));
        return false;
      }
      pump(deadline);
      collect_exits(false);
    }
    if (!c->ready) {
      notice(c->spec.name + " ended before it was ready");
      return false;
    }
  }
  return true;
}

void Supervisor::supervise(std::optional<Clock::time_point> deadline, RunResult& result) {
  for (;;) {
    auto now = Clock::now();
    if (stop_requests_ > 0) {
      result.ending = Ending::stop_requested;
      return;
    }
    if (deadline && now >= *deadline) {
      result.ending = Ending::duration_elapsed;
      return;
    }
    if (!any(false, {State::running, State::waiting_restart})) {
      result.ending = Ending::all_finished;
      return;
    }
    auto wake = now + kMaxPollInterval;
    if (deadline) wake = std::min(wake, *deadline);
    for (auto& c : children_)
      if (c->state == State::waiting_restart) wake = std::min(wake, c->restart_at);
    pump(wake);
    collect_exits(true);
    now = Clock::now();
    for (auto& c : children_)
      if (c->state == State::waiting_restart && now >= c->restart_at) start(*c);
  }
}

void Supervisor::stop_all(bool services) {
  auto in_group = [services](const Child& c) { return c.spec.service == services; };
  size_t running = 0;
  for (auto& c : children_) {
    if (!in_group(*c)) continue;
    if (c->state == State::running) {
      c->process->signal(SIGTERM);
      ++running;
    } else if (c->state == State::waiting_restart || c->state == State::pending) {
      c->state = State::stopped;
    }
  }
  if (running == 0) return;
  notice("stopping " + std::to_string(running) + (services ? " service(s)" : " component(s)"));
  const int requests_before = stop_requests_;
  const auto kill_at = Clock::now() + options_.stop_grace;
  bool killed = false;
  while (any(services, {State::running})) {
    bool impatient = stop_requests_ > requests_before;  // a second Ctrl-C
    if (!killed && (Clock::now() >= kill_at || impatient)) {
      for (auto& c : children_) {
        if (!in_group(*c) || c->state != State::running) continue;
        notice(c->spec.name + (impatient ? " killed (second stop request)"
                                         : " did not stop within " + seconds_text(to_seconds(options_.stop_grace)) +
                                               " of SIGTERM: killed"));
        c->killed = true;
        c->process->signal(SIGKILL);
      }
      killed = true;
    }
    pump(killed ? Clock::now() + milliseconds(50) : kill_at);
    collect_exits(false);
  }
}

void Supervisor::start(Child& c) {
  try {
    c.process = std::make_unique<process::Subprocess>(c.spec.spawn);
  } catch (const std::exception& e) {
    ExitRecord record;
    record.at_s = since_start(Clock::now());
    record.description = std::string("failed to start: ") + e.what();
    c.report.exits.push_back(record);
    notice("cannot start " + c.spec.name + ": " + e.what());
    schedule_restart_or_settle(c, false, milliseconds(0));
    return;
  }
  c.pidfd = open_pidfd(c.process->pid());
  Child* self = &c;
  c.process->set_line_handler([this, self](const std::string& line, bool is_stderr) {
    if (self->spec.service && !self->ready && line.find(self->spec.ready_line) != std::string::npos)
      self->ready = true;
    sink_(self->spec.name, line, is_stderr);
  });
  c.state = State::running;
  c.started_at = Clock::now();
  c.report.starts++;
  c.report.start_times_s.push_back(since_start(c.started_at));
  notice("started " + c.spec.name + " (pid " + std::to_string(c.process->pid()) + ")");
}

void Supervisor::pump(Clock::time_point until) {
  // Per running child its output pipes and its pidfd; a pidfd only wakes poll(), and
  // collect_exits() then finds out who ended.
  std::vector<pollfd> fds{{wake_pipe_[0], POLLIN, 0}};
  std::vector<process::Subprocess*> pipe_owner{nullptr};   // parallel to fds; nullptr: not a pipe
  auto cap = kMaxPollInterval;
  for (auto& c : children_) {
    if (c->state != State::running) continue;
    for (int fd : {c->process->stdout_fd(), c->process->stderr_fd()}) {
      if (fd < 0) continue;
      fds.push_back({fd, POLLIN, 0});
      pipe_owner.push_back(c->process.get());
    }
    if (c->pidfd >= 0) {
      fds.push_back({c->pidfd, POLLIN, 0});
      pipe_owner.push_back(nullptr);
    } else {
      cap = kExitPollInterval;
    }
  }
  auto left = std::chrono::duration_cast<milliseconds>(until - Clock::now());
  int timeout = static_cast<int>(std::clamp(left, milliseconds(0), cap).count());
  if (poll(fds.data(), fds.size(), timeout) <= 0) return;  // timeout, or EINTR from a signal
  if (fds[0].revents) {
    char drain[64];
    while (read(wake_pipe_[0], drain, sizeof drain) > 0) {
    }
  }
  for (size_t i = 1; i < fds.size(); ++i)
    if (fds[i].revents && pipe_owner[i]) pipe_owner[i]->read_available(fds[i].fd);
}

void Supervisor::collect_exits(bool supervising) {
  for (auto& c : children_) {
    if (c->state != State::running || !has_ended(c->process->pid())) continue;
    // Grandchildren left behind would hold the output pipes open and pile up over restarts.
    if (c->spec.spawn.new_process_group) kill(-c->process->pid(), SIGKILL);
    auto status = c->process->wait(std::chrono::seconds(1));  // reaps and reads the last output
    handle_exit(*c, status.value_or(process::ExitStatus{}), supervising);
  }
}

void Supervisor::handle_exit(Child& c, const process::ExitStatus& status, bool supervising) {
  auto now = Clock::now();
  auto uptime = std::chrono::duration_cast<milliseconds>(now - c.started_at);
  ExitRecord record;
  record.at_s = since_start(now);
  record.uptime_s = to_seconds(now - c.started_at);
  record.description = status.describe();
  if (status.exited) record.code = status.code;
  if (status.signaled) record.signal = status.signal;
  record.killed_after_grace = c.killed;
  c.report.exits.push_back(record);
  c.report.uptime_s += record.uptime_s;
  c.process.reset();
  c.close_pidfd();
  c.killed = false;
  if (!supervising) {
    c.state = State::stopped;
    notice(c.spec.name + " stopped (" + record.description + ")");
    return;
  }
  if (status.exited && status.code == kConfigurationErrorExitCode) {
    c.state = State::config_error;
    notice("configuration error: " + c.spec.name + " exited with code 2 (bad parameters or options); "
           "not restarted, see its log above");
    return;
  }
  notice(c.spec.name + " exited (" + record.description + ") after " + seconds_text(record.uptime_s));
  schedule_restart_or_settle(c, status.success(), uptime);
}

void Supervisor::schedule_restart_or_settle(Child& c, bool success, milliseconds uptime) {
  bool restart = c.spec.restart == RestartPolicy::always || (c.spec.restart == RestartPolicy::on_failure && !success);
  if (!restart) {
    c.state = success ? State::finished : State::failed;
    if (!success) notice(c.spec.name + " failed and is not restarted (restart: " +
                         std::string(to_string(c.spec.restart)) + ")");
    return;
  }
  auto delay = c.backoff.next_delay(uptime);
  c.state = State::waiting_restart;
  c.restart_at = Clock::now() + delay;
  notice("restarting " + c.spec.name + " in " + seconds_text(to_seconds(delay)));
}

bool Supervisor::any(bool services, std::initializer_list<State> states) const {
  for (auto& c : children_)
    if (c->spec.service == services && std::find(states.begin(), states.end(), c->state) != states.end()) return true;
  return false;
}

std::vector<ChildReport> Supervisor::report() const {
  std::vector<ChildReport> out;
  for (auto& c : children_) {
    ChildReport r = c->report;
    r.restarts = std::max(0, r.starts - 1);
    r.state = std::string(state_name(c->state));
    if (c->state == State::running) r.uptime_s += to_seconds(Clock::now() - c->started_at);
    out.push_back(std::move(r));
  }
  return out;
}

void Supervisor::notice(const std::string& message) { sink_("launch", message, true); }

double Supervisor::since_start(Clock::time_point t) const { return to_seconds(t - run_started_); }

}  // namespace humanav::launch
