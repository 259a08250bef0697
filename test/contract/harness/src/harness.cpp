#include <humanav/contract/harness.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <csignal>
#include <fcntl.h>
#include <mutex>
#include <stdexcept>
#include <sys/file.h>
#include <unistd.h>

namespace humanav::contract {

namespace {
constexpr unsigned kTestDomains = 220;   // ids 1..220 (Cyclone allows 0..232)
}  // namespace

int unique_domain() {
  // A pid-derived id alone can collide: on 25 Dec contract_calibration's estimate, a good fit,
  // disagreed with the truth like another robot's (offsets 1.25 deg RMS "off") while two tests
  // with simulators ran beside it - most likely one of them on the same domain.
  // Each id is claimed with a lock file that this process holds until it exits.
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto dir = std::filesystem::temp_directory_path();
  const unsigned start = static_cast<unsigned>(getpid()) * 7u;
  for (unsigned k = 0; k < kTestDomains; ++k) {
    const int domain = 1 + static_cast<int>((start + k) % kTestDomains);
    const auto path = dir / ("humanav-test-domain-" + std::to_string(domain) + ".lock");
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;   // the fd stays open: the claim lasts
    ::close(fd);
  }
  throw std::runtime_error("no free DDS domain for the test: all " + std::to_string(kTestDomains) + " are claimed in " +
                           dir.string());
}

std::string loopback_config() {
  const char* src = std::getenv("HUMANAV_SOURCE_DIR");
  std::string root = src ? src : HUMANAV_SOURCE_DIR_DEFAULT;
  return root + "/deploy/cyclonedds/loopback.xml";
}

ComponentUnderTest::ComponentUnderTest(const std::string& executable, int domain, const std::string& params_yaml,
                                       std::vector<std::string> extra_args) {
  process::SpawnOptions options;
  // Run from a shell or a debugger without ctest's environment: use this build's bin/.
  if (!std::getenv("HUMANAV_BIN_DIR")) setenv("HUMANAV_BIN_DIR", HUMANAV_BIN_DIR_DEFAULT, 0);
  options.argv = {executable, "--domain", std::to_string(domain), "--dds-config", loopback_config()};
  if (!params_yaml.empty()) {
    params_path_ = (std::filesystem::temp_directory_path() /
                    ("humanav-contract-" + std::to_string(getpid()) + "-" + std::to_string(domain) + "-" +
                     executable + ".yaml"))
                       .string();
    std::ofstream(params_path_) << params_yaml;
    options.argv.push_back("--params");
    options.argv.push_back(params_path_);
  }
  for (auto& a : extra_args) options.argv.push_back(a);
  process_ = std::make_unique<process::Subprocess>(options);
  pid_ = process_->pid();
  process_->set_line_handler([this](const std::string& line, bool) {
    std::lock_guard lock(mutex_);
    lines_.push_back(line);
    changed_.notify_all();
  });
  pump_ = std::thread([this] { pump(); });
}

ComponentUnderTest::~ComponentUnderTest() {
  if (running()) stop();
  {
    std::lock_guard lock(mutex_);
    stop_pump_ = true;
  }
  pump_.join();
  if (!params_path_.empty()) std::filesystem::remove(params_path_);
}

// The only thread that touches process_ after construction (Subprocess is not thread-safe).
void ComponentUnderTest::pump() {
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (stop_pump_) return;
    }
    if (auto s = process_->wait(std::chrono::milliseconds(0))) {
      std::lock_guard lock(mutex_);
      if (!exit_) {
        exit_ = s;
        changed_.notify_all();
      }
    }
    if (!process_->poll_output(20ms)) std::this_thread::sleep_for(10ms);
  }
}

void ComponentUnderTest::send(int sig) {
  std::lock_guard lock(mutex_);
  if (!exit_) ::kill(-pid_, sig);  // not reaped yet, so the pid is still ours
}

bool ComponentUnderTest::running() {
  std::lock_guard lock(mutex_);
  return !exit_.has_value();
}

process::ExitStatus ComponentUnderTest::stop(std::chrono::milliseconds grace) {
  send(SIGTERM);
  if (auto s = wait_exit(grace)) return *s;
  send(SIGKILL);
  return *wait_exit(10s);
}

std::optional<process::ExitStatus> ComponentUnderTest::wait_exit(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [this] { return exit_.has_value(); });
  return exit_;
}

bool ComponentUnderTest::wait_for_log(const std::string& pattern, std::chrono::milliseconds timeout) {
  std::regex re(pattern);
  std::unique_lock lock(mutex_);
  size_t checked = 0;
  return changed_.wait_for(lock, timeout, [&] {
    for (; checked < lines_.size(); ++checked)
      if (std::regex_search(lines_[checked], re)) return true;
    return false;
  });
}

std::vector<std::string> ComponentUnderTest::output() const {
  std::lock_guard lock(mutex_);
  return lines_;
}

std::string ComponentUnderTest::output_text() const {
  std::string s;
  for (auto& l : output()) s += l + "\n";
  return s;
}

Bus::Bus(int domain) : participant_(domain, loopback_config()) {}

}  // namespace humanav::contract
