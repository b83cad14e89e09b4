#include "interrupts.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <ctime>

namespace fourpop::client {
namespace {

sigset_t interrupt_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

Interrupts::Interrupts() {
  const sigset_t set = interrupt_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  watcher_ = std::jthread([this](std::stop_token stop) { watch(stop); });
}

Interrupts::~Interrupts() {
  watcher_.request_stop();
  if (watcher_.joinable()) watcher_.join();
}

void Interrupts::set_handler(std::function<void()> handler) {
  std::lock_guard lock(mutex_);
  handler_ = std::move(handler);
}

void Interrupts::clear_handler() {
  std::lock_guard lock(mutex_);
  handler_ = nullptr;
}

void Interrupts::watch(std::stop_token stop) {
  const sigset_t set = interrupt_signals();
  // Polling with a short timeout lets the destructor end the thread without a signal of its own.
  const timespec poll{0, 100'000'000};
  while (!stop.stop_requested()) {
    const int signal_number = sigtimedwait(&set, nullptr, &poll);
    if (signal_number < 0) continue;  // EAGAIN (timeout) or EINTR
    std::function<void()> handler;
    {
      std::lock_guard lock(mutex_);
      handler = handler_;
    }
    if (!handler || interrupted_.exchange(true)) {
      // Leave a live progress line ended, then behave like an unhandled signal.
      (void)!write(STDERR_FILENO, "\n", 1);
      std::_Exit(128 + signal_number);
    }
    handler();
  }
}

}  // namespace fourpop::client
