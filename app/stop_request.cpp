// Stop requests by signal (stop_request.hpp).
#include "stop_request.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace dynstab::app {

namespace {

// Written by the handler, read by the worker threads: a lock-free atomic is both
// async-signal-safe and free of data races (a volatile sig_atomic_t is only the first).
std::atomic<int> stop_signal_number{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  stop_signal_number.store(sig);
  std::signal(sig, SIG_DFL);  // a second one stops at once
  // write(2) is async-signal-safe, printf is not.
  static const char message[] =
      "\ndynstab: stopping: running solves save their state and stop at their next step, no new task "
      "starts (signal again to stop at once)\n";
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, message, sizeof message - 1);
}

}  // namespace

void install_stop_handlers() {
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGINT, on_stop_signal);
}

bool stop_requested() { return stop_signal_number.load() != 0; }

int stop_signal() { return stop_signal_number.load(); }

}  // namespace dynstab::app
