#include <humanav/runtime/stop_signal.hpp>

#include <pthread.h>

namespace humanav::runtime {
namespace {
// Sent by the destructor to end the waiting thread without stopping anything.
constexpr int kWakeSignal = SIGUSR2;
}  // namespace

StopSignal::StopSignal() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  sigaddset(&set_, kWakeSignal);
  pthread_sigmask(SIG_BLOCK, &set_, nullptr);
}

StopSignal::~StopSignal() { finish(); }

void StopSignal::finish() {
  if (thread_.joinable()) {
    pthread_kill(thread_.native_handle(), kWakeSignal);
    thread_.join();
  }
}

void StopSignal::start(std::function<void()> on_stop) {
  thread_ = std::thread([this, on_stop = std::move(on_stop)] {
    int sig = 0;
    sigwait(&set_, &sig);
    if (sig != kWakeSignal) on_stop();
  });
}

}  // namespace humanav::runtime
