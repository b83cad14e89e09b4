#pragma once
// Ctrl-C handling without a global signal handler: SIGINT/SIGTERM are blocked in every thread
// (threads started later inherit the mask) and one watcher thread receives them with
// sigtimedwait, then runs the handler the current command installed, on an ordinary thread
// where it may call ClientContext::TryCancel or std::stop_source::request_stop.
#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

namespace fourpop::client {

class Interrupts {
 public:
  // Construct before any other thread exists (first thing in main).
  Interrupts();
  ~Interrupts();
  Interrupts(const Interrupts&) = delete;
  Interrupts& operator=(const Interrupts&) = delete;

  // The handler runs on the first signal; a second signal, or one with no handler installed,
  // ends the process with 128 + signal number, as an unhandled Ctrl-C would.
  void set_handler(std::function<void()> handler);
  void clear_handler();
  bool interrupted() const noexcept { return interrupted_.load(); }

 private:
  void watch(std::stop_token stop);

  std::mutex mutex_;
  std::function<void()> handler_;
  std::atomic<bool> interrupted_{false};
  std::jthread watcher_;
};

// Installs a handler for one scope.
class InterruptScope {
 public:
  InterruptScope(Interrupts* interrupts, std::function<void()> handler) : interrupts_(interrupts) {
    if (interrupts_) interrupts_->set_handler(std::move(handler));
  }
  ~InterruptScope() {
    if (interrupts_) interrupts_->clear_handler();
  }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  Interrupts* interrupts_;
};

}  // namespace fourpop::client
